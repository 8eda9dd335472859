# check_include_tree.cmake - fail if a header's include tree reaches a file it
# must not (design.md "Layout": no single-rotation or detail header pulls in the
# batch layer). Run by ctest (tests/cpp/CMakeLists.txt), one test per header:
#
#   cmake -DCXX=<g++ or clang++> -DHEADER=eigrot/euler.hpp -DSOURCE=<file.cpp>
#         -DINCLUDES="<dir>|<dir>..." -DFORBID=<regex> -P check_include_tree.cmake
#
# SOURCE holds `#include <HEADER>` alone. It is preprocessed with -H, which
# prints every file opened, nested or not, one per line, its depth as dots
# (". a.hpp", ".. b.hpp" included by a.hpp); a line matching FORBID fails the
# test, which prints the chain of includes that led there. This closes the gap
# of the guard-macro check (EIGROT_BATCH_LAYER), which sees only batch headers
# that define the macro or include one that does.
foreach(v CXX HEADER SOURCE INCLUDES FORBID)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_include_tree.cmake: -D${v}=... is required")
  endif()
endforeach()

string(REPLACE "|" ";" _dirs "${INCLUDES}")
set(_flags -std=c++17 -E -H -o /dev/null)
foreach(d IN LISTS _dirs)
  list(APPEND _flags "-I${d}")
endforeach()
execute_process(COMMAND "${CXX}" ${_flags} "${SOURCE}"
                RESULT_VARIABLE _rc ERROR_VARIABLE _tree OUTPUT_QUIET)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "<${HEADER}>: preprocessing failed (${_rc}):\n${_tree}")
endif()

# The tree: lines "<dots> <path>"; keep the open chain of ancestors by depth.
string(REPLACE "\n" ";" _lines "${_tree}")
set(_chain "")
set(_seen 0)
set(_bad "")
foreach(line IN LISTS _lines)
  if(NOT line MATCHES "^(\\.+) (.+)$")
    continue()  # "Multiple include guards may be useful for:" and its list
  endif()
  string(LENGTH "${CMAKE_MATCH_1}" _depth)
  # (normalised: "eigrot/batch/../detail/x.hpp" is no batch header)
  get_filename_component(_file "${CMAKE_MATCH_2}" ABSOLUTE)
  math(EXPR _keep "${_depth} - 1")
  if(_keep GREATER 0)
    list(SUBLIST _chain 0 ${_keep} _chain)
  else()
    set(_chain "")
  endif()
  # report where the tree enters forbidden ground, not every file below that
  set(_inside FALSE)
  foreach(f IN LISTS _chain)
    if(f MATCHES "${FORBID}")
      set(_inside TRUE)
    endif()
  endforeach()
  list(APPEND _chain "${_file}")
  math(EXPR _seen "${_seen} + 1")
  if(NOT _inside AND _file MATCHES "${FORBID}")
    list(JOIN _chain "\n    -> " _path)
    string(APPEND _bad "  <${HEADER}>\n    -> ${_path}\n")
  endif()
endforeach()

if(_seen EQUAL 0)
  message(FATAL_ERROR "<${HEADER}>: ${CXX} -H printed no include tree:\n${_tree}")
endif()
if(_bad)
  message(FATAL_ERROR "<${HEADER}> must not include anything matching '${FORBID}' "
                      "(design.md \"Layout\"), but its include tree does:\n${_bad}")
endif()
message(STATUS "<${HEADER}>: ${_seen} files in its include tree, none matching '${FORBID}'")
