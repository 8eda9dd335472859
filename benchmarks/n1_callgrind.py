"""Instructions per N = 1 call of the --algebra-n1 rows of bench.py, under callgrind.

Timings at N = 1 are noisy on a shared machine; instruction counts are not.
Each row's eigrot call runs K times inside one ``functools.reduce`` (after a
warm-up); callgrind collects inside ``functools_reduce`` only and dumps after
each, so every row gets its own count, the loop's own call overhead included
(as a timing loop has it). Usage::

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect=functools_reduce \\
        --dump-after=functools_reduce --callgrind-out-file=/tmp/n1.%p.out \\
        python benchmarks/n1_callgrind.py [NAME ...] > /tmp/n1.names
    python benchmarks/n1_callgrind.py --report /tmp/n1.names /tmp/n1.PID.out

About 4600 instructions take 1 us on the reference machine (Python included).
"""

import functools
import re
import sys
import warnings
from pathlib import Path

K = 1000


def run(names):
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import bench

    rows = {name: fe for name, fe, _fs, _note in bench.algebra_n1_rows()}
    q1 = bench.np.array([0.5] * 4)
    rows["control: quat_to_matrix"] = lambda: bench.eigrot.quat_to_matrix(q1)
    rows["control: nothing"] = lambda: None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in names or list(rows):
            fe = rows[name]
            for _ in range(20):
                fe()
            functools.reduce(lambda acc, _i, fe=fe: fe(), range(K), None)
            print(name)


def report(names_file, dumps):
    names = Path(names_file).read_text().split("\n")
    files = sorted(dumps, key=lambda p: int(re.search(r"\.(\d+)$", p).group(1))
                   if re.search(r"\.(\d+)$", p) else 0)
    counts = []
    for f in files:
        m = re.search(r"^(?:summary|totals): (\d+)", Path(f).read_text(), re.M)
        if m and int(m.group(1)) > 0:
            counts.append(int(m.group(1)))
    for name, c in zip([n for n in names if n], counts):
        print(f"{name:26s} {c / K:8.0f} instructions per call")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--report"]:
        report(sys.argv[2], sys.argv[3:])
    else:
        run(sys.argv[1:])
