"""Domains as plugins: ``domain.yaml`` plus the domain's own ``.lp`` files.

A domain is a folder holding ``domain.yaml``::

    description: one line
    classes: [person]            # object classes; the first is the main class
    modules:                     # encodings, in load order
      - core/observations        #   built-in: encodings/<name>.lp
      - my_event.lp              #   ending in .lp: a file in the domain's folder
    constants: {cost_enters: 10} # integer constants handed to clingo (-c name=value)
    tracker: {...}               # vxp.tracking.TrackerConfig fields
    abduction_tracker: {...}     # overrides of tracker: for the tracklets abduction judges
    evidence: {...}              # vxp.evidence.EvidenceConfig fields (abduction's parameters)
    facts: {...}                 # vxp.facts.FactConfig fields
    solver: {...}                # vxp.abduction.SolverConfig fields

Domains are found in the built-in ``domains/`` folder, in folders given with
``--domain-path`` or ``VXP_DOMAIN_PATH`` (``:``-separated), and in installed packages that
declare the entry-point group ``vxp.domains`` (the entry point's value names a package whose
folder holds domain folders, or a ``module:attribute`` that gives such a folder).
"""

from __future__ import annotations

import math
import os
import re
import typing
from dataclasses import dataclass, field, fields
from importlib import metadata
from pathlib import Path

import yaml

from vxp.errors import VxpError

PKG = Path(__file__).resolve().parent


def _resource(name: str) -> Path:
    """A top-level resource folder: inside the installed package, or in the source tree."""
    inside = PKG / name
    return inside if inside.is_dir() else PKG.parent / name


ENCODINGS = _resource("encodings")
BUILTIN_DOMAINS = _resource("domains")
EXAMPLES = _resource("examples")

KEYS = {"description": str, "classes": list, "modules": list, "constants": dict,
        "tracker": dict, "abduction_tracker": dict, "evidence": dict, "facts": dict, "solver": dict,
        "window": dict, "example": str, "detectors": list}
REQUIRED = ("description", "classes", "modules")


@dataclass
class Domain:
    """A loaded, validated domain."""

    name: str
    folder: Path
    origin: str
    description: str
    classes: list[str]
    modules: list[Path]
    constants: dict[str, int] = field(default_factory=dict)
    tracker: dict = field(default_factory=dict)
    #: overrides of ``tracker`` for the tracklets abduction starts from (it judges short and
    #: unsure tracklets itself, so it may want more of them than Σ_trk alone should output)
    abduction_tracker: dict = field(default_factory=dict)
    evidence: dict = field(default_factory=dict)  #: vxp.evidence.EvidenceConfig fields
    facts: dict = field(default_factory=dict)
    solver: dict = field(default_factory=dict)
    window: dict = field(default_factory=dict)
    example: Path | None = None
    #: the built-in detectors ``vxp solve --video`` uses (vxp.detection.DETECTORS); none:
    #: the default ones of the domain's classes
    detectors: list[str] | None = None

    def effective_constants(self) -> dict[str, int | str]:
        """Every ``#const`` of the domain's modules as it solves: the encodings' defaults
        (read with clingo's own parser), overridden by the domain's ``constants``."""
        import clingo.ast

        found: dict[str, int | str] = {}

        def take(stm) -> None:
            if stm.ast_type == clingo.ast.ASTType.Definition:
                v = stm.value
                sym = v.symbol if v.ast_type == clingo.ast.ASTType.SymbolicTerm else None
                found.setdefault(stm.name, sym.number if sym is not None and
                                 sym.type == clingo.SymbolType.Number else str(v))

        messages: list[str] = []
        try:
            clingo.ast.parse_files([str(m) for m in self.modules], take,
                                   logger=lambda code, msg: messages.append(msg.strip()))
        except RuntimeError:
            msg = messages[0].splitlines()[0] if messages else "syntax error in an encoding"
            raise VxpError(msg.replace(": error: ", ": ", 1) + " (clingo)") from None
        return {**found, **self.constants}

    @property
    def class_ids(self) -> dict[int, str]:
        from vxp.observations import CLASS_IDS

        return {CLASS_IDS.get(c, i + 1): c for i, c in enumerate(self.classes)}


def _conforms(v, hint) -> bool:
    """Does YAML value ``v`` fit a dataclass field's type hint (int, float, str, bool, X | None)?"""
    args = typing.get_args(hint)
    if args and type(None) in args:
        return v is None or any(_conforms(v, a) for a in args if a is not type(None))
    hint = typing.get_origin(hint) or hint
    if hint is float:  # finite: YAML's .nan and .inf are no setting
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
    if hint is int:
        return isinstance(v, int) and not isinstance(v, bool)
    return isinstance(v, hint)


def _check_fields(path: Path, section: str, value: dict, cls) -> None:
    # the dataclass's fields, not every annotation (Settings' own CHOICES is none)
    names = {f.name for f in fields(cls)}
    hints = {k: h for k, h in typing.get_type_hints(cls).items() if k in names}
    for k, v in value.items():
        if k not in hints:
            raise VxpError(f"unknown key '{section}.{k}' (known: {', '.join(sorted(hints))})", path)
        if not _conforms(v, hints[k]):
            want = getattr(hints[k], "__name__", str(hints[k]))
            if isinstance(v, float) and not math.isfinite(v):
                raise VxpError(f"key '{section}.{k}': {v!r} is not a finite number", path)
            raise VxpError(f"key '{section}.{k}': {v!r} is a {type(v).__name__}, expected {want}", path)
    try:
        cls(**value)
    except ValueError as e:
        raise VxpError(f"key '{section}.{e}'", path) from None


_IDENT = re.compile(r"[a-z_][A-Za-z0-9_']*")
#: clingo's integers are 32-bit and wrap silently beyond
INT_LIMIT = 2**31 - 1


def check_constant(name: str, value: int, where=None) -> None:
    """A constant a domain or the user sets: a clingo identifier with a 32-bit value."""
    if not _IDENT.fullmatch(name):
        raise VxpError(f"constant {name!r} is not a clingo identifier (a lower-case letter or _ "
                       "first, then letters, digits, _)", where)
    if not -INT_LIMIT <= value <= INT_LIMIT:
        raise VxpError(f"constant {name}={value} is beyond clingo's 32-bit integers", where)


def _sections() -> dict[str, type]:
    """The settings class each section of domain.yaml is checked against (imported here, not
    at the top: the stages' modules pull in numpy, scipy and clingo, which listing domains
    does not need)."""
    from vxp.abduction import SolverConfig
    from vxp.evidence import EvidenceConfig
    from vxp.facts import FactConfig
    from vxp.tracking import TrackerConfig
    from vxp.windowing import WindowConfig

    return {"tracker": TrackerConfig, "abduction_tracker": TrackerConfig,
            "evidence": EvidenceConfig, "facts": FactConfig, "solver": SolverConfig,
            "window": WindowConfig}


def _read_yaml(path: Path) -> dict:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise VxpError("no domain.yaml in the domain folder", path) from None
    except UnicodeDecodeError:
        raise VxpError("undecodable bytes (not UTF-8 text)", path) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise VxpError(f"invalid YAML: {getattr(e, 'problem', e)}", path,
                       mark.line + 1 if mark else None) from None
    if not isinstance(data, dict):
        raise VxpError("expected a mapping of keys (description, classes, modules, ...)", path)
    for k, v in data.items():
        if k not in KEYS:
            raise VxpError(f"unknown key '{k}' (known: {', '.join(KEYS)})", path)
        if not isinstance(v, KEYS[k]):
            raise VxpError(f"key '{k}': expected a {KEYS[k].__name__}, got {type(v).__name__}", path)
    for k in REQUIRED:
        if k not in data:
            raise VxpError(f"missing key '{k}'", path)
    if not data["classes"] or not all(isinstance(c, str) for c in data["classes"]):
        raise VxpError("key 'classes': expected a non-empty list of class names", path)
    return data


def _modules(folder: Path, data: dict, path: Path) -> list[Path]:
    modules = []
    for m in data["modules"]:
        if not isinstance(m, str):
            raise VxpError(f"key 'modules': entry {m!r} is not a string", path)
        p = folder / m if m.endswith(".lp") else ENCODINGS / f"{m}.lp"
        if not p.is_file():
            raise VxpError(f"key 'modules': module '{m}' not found (looked for {p})", path)
        modules.append(p)
    return modules


def load_domain(folder: str | Path, origin: str = "path") -> Domain:
    """Load and validate ``folder/domain.yaml``."""
    folder = Path(folder)
    path = folder / "domain.yaml"
    data = _read_yaml(path)
    modules = _modules(folder, data, path)
    constants = data.get("constants", {})
    for k, v in constants.items():
        if not isinstance(v, int) or isinstance(v, bool):
            raise VxpError(f"key 'constants.{k}': {v!r} is not an integer", path)
        check_constant(str(k), v, path)
    sections = {name: dict(data.get(name, {})) for name in _sections()}
    for name, cls in _sections().items():
        _check_fields(path, name, sections[name], cls)
    example = None
    if "example" in data:
        example = (folder / data["example"]).resolve()
        if not example.exists():
            raise VxpError(f"key 'example': {data['example']} not found", path)
    detectors = data.get("detectors")
    if detectors is not None:
        from vxp.detection import DETECTORS

        for n in detectors:
            if n not in DETECTORS:
                raise VxpError(f"key 'detectors': unknown detector {n!r} (built in: "
                               f"{', '.join(DETECTORS)})", path)
    return Domain(name=folder.name, folder=folder, origin=origin,
                  description=data["description"].strip(), classes=list(data["classes"]),
                  modules=modules, constants=dict(constants), example=example,
                  detectors=list(detectors) if detectors is not None else None, **sections)


def _entry_point_folders() -> list[tuple[Path, str]]:
    out = []
    for ep in metadata.entry_points(group="vxp.domains"):
        try:
            obj = ep.load()
        except Exception as e:  # a broken third-party plugin must not break vxp
            from vxp.errors import warn

            warn(f"cannot load domain entry point {ep.name} ({ep.value}): {e}")
            continue
        folder = Path(obj) if isinstance(obj, (str, os.PathLike)) else Path(obj.__file__).parent
        out.append((folder, f"entry point {ep.name}"))
    return out


def search_path(extra: list[str] | None = None) -> list[tuple[Path, str]]:
    """Folders holding domain folders, in priority order (earlier wins)."""
    out = [(Path(p), "--domain-path") for p in (extra or [])]
    env = os.environ.get("VXP_DOMAIN_PATH", "")
    out += [(Path(p), "VXP_DOMAIN_PATH") for p in env.split(os.pathsep) if p]
    out += _entry_point_folders()
    out.append((BUILTIN_DOMAINS, "built-in"))
    return out


def discover(extra: list[str] | None = None) -> dict[str, tuple[Path, str]]:
    """Every domain found: name -> (folder, origin)."""
    found: dict[str, tuple[Path, str]] = {}
    for base, origin in search_path(extra):
        if (base / "domain.yaml").is_file():  # a path may name a domain folder itself
            found.setdefault(base.name, (base, origin))
            continue
        if not base.is_dir():
            continue
        for d in sorted(base.iterdir()):
            if (d / "domain.yaml").is_file():
                found.setdefault(d.name, (d, origin))
    return found


def get_domain(name: str, extra: list[str] | None = None) -> Domain:
    found = discover(extra)
    if name not in found:
        known = ", ".join(sorted(found)) or "none"
        raise VxpError(f"unknown domain '{name}' (available: {known})")
    folder, origin = found[name]
    return load_domain(folder, origin)
