import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "TUD-Campus"


def vxp(*args, cwd=None, env=None):
    """Run the CLI in a subprocess, as a user would."""
    return subprocess.run([sys.executable, "-m", "vxp", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env=env)


def make_seq(tmp_path, det_lines, seqinfo=True, width=640, height=480, length=10, name="seq"):
    d = tmp_path / name
    (d / "det").mkdir(parents=True)
    (d / "det" / "det.txt").write_text("".join(l + "\n" for l in det_lines))
    if seqinfo:
        (d / "seqinfo.ini").write_text(f"[Sequence]\nname={name}\nimDir=img1\nframeRate=25\n"
                                       f"seqLength={length}\nimWidth={width}\nimHeight={height}\n")
    return d
