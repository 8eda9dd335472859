# discover_tests.cmake - one ctest test per doctest TEST_CASE of the C++ test
# executable, named after the header its file tests ("batch/euler: <test case>").
# Run after every build of the executable (tests/cpp/CMakeLists.txt), as CMake's
# doctest_discover_tests does; unlike it, this one serves an executable built
# from many test files: one listing (--reporters=xml gives each test case's
# file), each test case prefixed by its file's header and run with
# --source-file=<its file> --test-case=<its name>, so a failure names the test
# and two files' test cases of the same name never run together. A test case
# whose file is not in FILES (a TEST_CASE in a helper header) is an error, as is
# an executable with no test case, and so is a ctest test that runs no test case
# (FAIL_REGULAR_EXPRESSION on doctest's summary): nothing goes unrun unnoticed. Names may hold
# ';' (doctestAddTests splits them there into two tests that each run nothing).
#
# -D TEST_EXECUTABLE=<exe> -D CTEST_FILE=<output> -D TEST_WORKING_DIR=<dir>
# -D SOURCE_DIR=<tests/cpp> -D FILES=<file>=<header>|<file>=<header>|...  (file: path
#    relative to SOURCE_DIR, as the compiler saw it (__FILE__);
#    header: the test name's prefix, "batch/euler")
execute_process(
  COMMAND "${TEST_EXECUTABLE}" --list-test-cases --reporters=xml
  OUTPUT_VARIABLE _out
  RESULT_VARIABLE _rc
  WORKING_DIRECTORY "${TEST_WORKING_DIR}")
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "discover_tests: '${TEST_EXECUTABLE} --list-test-cases' failed (${_rc}):\n${_out}")
endif()

# CMake lists split at ';': hold the names' semicolons as a token that the XML
# cannot contain ('<' is escaped there), restored when the script is written.
string(REPLACE ";" "<SEMI>" _out "${_out}")
string(REGEX MATCHALL "<TestCase [^\n]*/>" _cases "${_out}")

string(REPLACE "|" ";" _files "${FILES}")

# (the entities' own ';' is held as <SEMI> here)
function(_xml_unescape var text)
  string(REPLACE "&lt<SEMI>" "<" text "${text}")
  string(REPLACE "&gt<SEMI>" ">" text "${text}")
  string(REPLACE "&quot<SEMI>" "\"" text "${text}")
  string(REPLACE "&apos<SEMI>" "'" text "${text}")
  string(REPLACE "&amp<SEMI>" "&" text "${text}")
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

set(_script "")
set(_count 0)
foreach(_case IN LISTS _cases)
  if(NOT _case MATCHES " name=\"([^\"]*)\"")
    message(FATAL_ERROR "discover_tests: no name in ${_case}")
  endif()
  set(_name "${CMAKE_MATCH_1}")
  if(NOT _case MATCHES " filename=\"([^\"]*)\"")
    message(FATAL_ERROR "discover_tests: no filename in ${_case}")
  endif()
  set(_path "${CMAKE_MATCH_1}")
  _xml_unescape(_name "${_name}")
  _xml_unescape(_path "${_path}")
  string(REPLACE "<SEMI>" ";" _name "${_name}")
  string(REPLACE "<SEMI>" ";" _path "${_path}")
  set(_prefix "")
  foreach(_entry IN LISTS _files)
    string(FIND "${_entry}" "=" _eq)
    string(SUBSTRING "${_entry}" 0 ${_eq} _file)
    math(EXPR _eq "${_eq} + 1")
    string(SUBSTRING "${_entry}" ${_eq} -1 _header)
    if(_path STREQUAL "${SOURCE_DIR}/${_file}")
      set(_prefix "${_header}: ")
      break()
    endif()
  endforeach()
  if(_prefix STREQUAL "")
    message(FATAL_ERROR "discover_tests: test case '${_name}' is in ${_path}, not one of the test files")
  endif()
  # doctest's filters are comma-separated lists of wildcard patterns.
  string(REPLACE "," "\\," _filter_name "${_name}")
  string(REPLACE "," "\\," _filter_path "${_path}")
  string(APPEND _script
    "add_test([==[${_prefix}${_name}]==] [==[${TEST_EXECUTABLE}]==] "
    "[==[--source-file=${_filter_path}]==] [==[--test-case=${_filter_name}]==])\n"
    "set_tests_properties([==[${_prefix}${_name}]==] PROPERTIES WORKING_DIRECTORY "
    "[==[${TEST_WORKING_DIR}]==] FAIL_REGULAR_EXPRESSION [==[test cases: 0 [|]]==])\n")
  math(EXPR _count "${_count} + 1")
endforeach()
if(_count EQUAL 0)
  message(FATAL_ERROR "discover_tests: ${TEST_EXECUTABLE} lists no test case:\n${_out}")
endif()
if(_out MATCHES "<OverallResultsTestCases unskipped=\"([0-9]+)\"" AND NOT CMAKE_MATCH_1 EQUAL _count)
  message(FATAL_ERROR "discover_tests: ${CMAKE_MATCH_1} test cases listed, ${_count} parsed")
endif()
file(WRITE "${CTEST_FILE}" "${_script}")
