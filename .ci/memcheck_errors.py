"""Counts the valgrind memcheck errors attributed to phfast: error records
(valgrind --xml) with a stack frame inside phfast's extension module
(`phfast/_core.*.so`), other than the dynamic loader mapping it. Leak
records are not counted (CPython does not free its objects at exit). Prints them and
exits 1 if there is any; errors of CPython, numpy or the loader alone are
listed as a count only."""

import sys
import xml.etree.ElementTree as ET


def main(path: str) -> int:
    root = ET.parse(path).getroot()
    ours, others = [], 0
    for err in root.iter("error"):
        frames = [(f.findtext("obj") or "", f.findtext("fn") or "") for f in err.iter("frame")]
        if (err.findtext("kind") or "").startswith("Leak_"):
            continue  # CPython keeps its objects at exit by design: not counted
        in_core = any(obj.rsplit("/", 1)[-1].startswith("_core.") and obj.endswith(".so") for obj, _ in frames)
        loader = any(fn.startswith("_dl_") or fn in ("dl_open_worker", "do_dlopen") for _, fn in frames)
        if in_core and not loader:
            ours.append(err)
        else:
            others += 1
    for err in ours:
        print(err.findtext("kind"), err.findtext("what") or err.findtext("xwhat/text"))
        for f in list(err.iter("frame"))[:12]:
            print("   ", f.findtext("fn"), f.findtext("obj"), f.findtext("file"), f.findtext("line"))
    print(f"memcheck: {len(ours)} error(s) attributed to phfast, {others} elsewhere (CPython, numpy, loader)")
    return 1 if ours else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
