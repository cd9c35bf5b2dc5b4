"""The EurOtop dike with its seaward end cut off and an inlet in place of the paddle: does the
shortened flume give the full flume's design answers, and for how much less?

Writes ``eurotop_dike`` (the built-in case, its committed spacing and record) with the first
``--cut`` metres of the flume removed: everything moves seaward by ``--cut``, the paddle and its
active absorption go, and an ``[inlet]`` at the new x = 0 imposes the same sea as it would be
``--cut`` metres from the paddle (``inlet.paddle_distance``), absorbing what the dike reflects.
Then it runs ``coastsph validate`` on it; the report is set beside the committed full-flume
report (docs/validation/eurotop_dike_dx0.025) by hand, in docs/validation/open_boundaries.md.

    python studies/open_dike_study.py --cut 1.4 --run-dir runs/dike_open
    python studies/open_dike_study.py --cut 1.4 --run-dir runs/dike_open --write-only
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def cut_case(cut: float) -> str:
    """The TOML text of eurotop_dike with its first ``cut`` metres replaced by an inlet."""
    src = ROOT / "src" / "coastsph" / "cases" / "eurotop_dike.toml"
    d = tomllib.loads(src.read_text())
    d["name"] = "eurotop_dike_open"
    d["description"] = d["description"] + f" (first {cut:g} m cut, inlet)"
    d["flume"]["length"] = round(d["flume"]["length"] - cut, 6)
    for s in d["structures"]:
        s["toe"] = round(s["toe"] - cut, 6)
    for p in d["probes"]:
        for k in ("x", "x0", "x1"):
            if k in p:
                p[k] = round(p[k] - cut, 6)
    wm = d["wavemaker"]
    wm.pop("active_absorption", None)
    wm.pop("type", None)
    d["inlet"] = {"paddle_distance": cut}
    return _toml(d)


def _toml(d: dict) -> str:
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace('"', '\\"') + '"'
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        return repr(v)
    top = [f"{k} = {val(v)}" for k, v in d.items() if not isinstance(v, (dict, list))
           or (isinstance(v, list) and not (v and isinstance(v[0], dict)))]
    out = ["\n".join(top)]
    for k, v in d.items():
        if isinstance(v, dict):
            out.append(f"[{k}]\n" + "\n".join(f"{a} = {val(b)}" for a, b in v.items()))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                out.append(f"[[{k}]]\n" + "\n".join(f"{a} = {val(b)}" for a, b in item.items()))
    return "\n\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cut", type=float, default=1.4)
    ap.add_argument("--run-dir", default="runs/dike_open")
    ap.add_argument("--write-only", action="store_true")
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args(argv)
    run = Path(a.run_dir)
    run.parent.mkdir(parents=True, exist_ok=True)
    case = run.with_suffix(".toml")
    case.write_text(cut_case(a.cut))
    print(case)
    if a.write_only:
        return 0
    cmd = ["coastsph", "validate", str(case), "--run-dir", str(run), "--no-progress"]
    for s in a.set:
        cmd += ["--set", s]
    return subprocess.call(cmd)


if __name__ == "__main__":
    sys.exit(main())
