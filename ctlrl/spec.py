"""experiments.yaml -> typed, validated experiment specs (variants, profiles, grids, seeds).

An experiment is written once at the dissertation's settings (the ``paper`` profile); a
profile overrides sizes only (seeds, step counts, evaluation counts, grid resolution), never
the method; variants are the curves or panels a figure compares and may change anything of
the method. Every run is one (experiment, variant, profile, seed) with a fully resolved
config whose hash identifies it in the results database.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .algorithms import ALGORITHMS, Algorithm
from .envs import SYSTEMS, System
from .errors import CtlrlError, UsageError
from .identity import config_hash, work_key
from .schema import FieldError, resolve_params

PROFILES = ("smoke", "quick", "paper")
DEFAULT_PROFILE = "quick"
EXPERIMENT_KEYS = {
    "description": "a one-line description",
    "label": "its short name in figure legends and panel titles, e.g. 'case 1' or 'TD3'",
    "figures": "the figure numbers this experiment feeds, e.g. ['3.4']",
    "system": "the plant: {name, params}",
    "agent": "the controller or learner: {algo, params}",
    "protocol": "steps, evaluation cadence and checkpoints",
    "grid": "parameter axes swept as one batch, e.g. {xi1: {start, stop, num}}",
    "seeds": "a list of seeds or a count",
    "variants": "named overrides, one per curve or panel",
    "profiles": "size overrides for smoke / quick / paper",
}
METHOD_KEYS = ("system", "agent", "protocol", "grid", "seeds")
VARIANT_LABEL_KEYS = {
    "label": "its short name in legends and panel titles",
    "figures": "the figures this variant feeds (default: all of its experiment's)",
    "profiles": "this variant's own size overrides, applied after the experiment's",
}


class SpecError(CtlrlError):
    """A problem in experiments.yaml: names the file, the YAML path (and line) and what was expected."""

    def __init__(self, file: str | Path, path: str, message: str, line: int | None = None):
        self.file, self.path, self.message, self.line = str(file), path, message, line
        where = f"{self.file}:{line}" if line else self.file
        super().__init__(f"{where}: {path}: {message}" if path else f"{where}: {message}")


@dataclass(frozen=True)
class RunSpec:
    """One run: the unit the store keeps a row for."""

    id: str
    experiment: str
    variant: str
    profile: str
    seed: int
    config: dict = field(compare=False, hash=False)

    @property
    def algo(self) -> str:
        """The algorithm's name (``agent.algo``)."""
        return self.config["agent"]["algo"]

    @property
    def algorithm(self):
        """The algorithm's declaration (algorithms/): its schemas, rules and run code's entry point."""
        return ALGORITHMS[self.algo]

    @property
    def work_key(self) -> str:
        """The hash of what the run computes (identity.work_key): equal keys are the same computation."""
        return work_key(self.config)

    @property
    def execution(self) -> dict:
        """Where and how the run computes, as its config says (spec.EXECUTION_DEFAULTS fill the rest)."""
        return {**EXECUTION_DEFAULTS, **self.config.get("execution", {})}


@dataclass
class Experiment:
    """One experiment of experiments.yaml: its base settings, variants, profiles and the figures it feeds."""

    name: str
    description: str
    figures: list[str]
    base: dict
    variants: dict[str, dict]
    profiles: dict[str, dict]
    catalog: Catalog
    label: str = ""
    variant_labels: dict[str, str] = field(default_factory=dict)
    variant_figures: dict[str, list[str]] = field(default_factory=dict)
    variant_profiles: dict[str, dict[str, dict]] = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)  # ``ctlrl run --set key=value``: laid over everything

    @property
    def variant_names(self) -> list[str]:
        """The variants' names (``default`` for an experiment without variants)."""
        return list(self.variants) or ["default"]

    def summary(self) -> dict:
        """What ``ctlrl list`` shows of it: figures, system, algorithm, variants, paper seeds, profiles."""
        cfg = self.resolve(self.variant_names[0], "paper")
        return {
            "name": self.name,
            "figures": list(self.figures),
            "system": cfg["system"]["name"],
            "algorithm": cfg["agent"]["algo"],
            "variants": list(self.variant_names),
            "seeds_paper": len(cfg["seeds"]),
            "profiles": [p for p in PROFILES if p in self.profiles or p == "paper"],
            "description": self.description,
        }

    def variant_label(self, variant: str) -> str:
        """The variant's ``label``; the experiment's for its only variant 'default'; else the variant's name."""
        if variant in self.variant_labels:
            return self.variant_labels[variant]
        return self.label or variant if variant == "default" else variant

    def feeds(self, figure: str) -> list[str]:
        """The variants whose runs figure ``figure`` draws (none when it draws nothing of this experiment)."""
        return [v for v in self.variant_names if figure in self.variant_figures.get(v, self.figures)]

    @property
    def algo(self) -> str:
        """The algorithm of its first variant (every variant of a shipped experiment runs the same one)."""
        return self.resolve(self.variant_names[0], "paper")["agent"]["algo"]

    def system_params(self, variant: str, profile: str) -> dict:
        """The resolved ``system.params`` of one variant (e.g. the xi of a virtual system)."""
        return self.resolve(variant, profile)["system"]["params"]

    def resolve(self, variant: str, profile: str) -> dict:
        """The fully resolved config of one variant at one profile (seeds included, as a list)."""
        return self.catalog._resolve(self, variant, profile)

    def runs(
        self,
        profile: str,
        seeds: list[int] | None = None,
        variants: list[str] | None = None,
        execution: dict | None = None,
    ) -> list[RunSpec]:
        """The runs of this experiment at ``profile``. ``execution`` is where and how they compute, where that
        moves their numbers: ``{"device": "cuda"}``, ``{"arithmetic": "portable"}`` (arithmetic.py); it enters
        the config (and so the run id) only when it says something, so a native CPU run keeps its id."""
        execution = canonical_execution(execution)
        out = []
        for v in variants or self.variant_names:
            if v not in self.variant_names:
                raise SpecError(
                    self.catalog.file,
                    f"experiments.{self.name}.variants",
                    f"no variant {v!r}; this experiment has: {', '.join(self.variant_names)}",
                )
            cfg = self.resolve(v, profile)
            job = self.catalog.algorithms[cfg["agent"]["algo"]]
            if seeds is not None and job.deterministic and len(seeds) > 1:
                raise SpecError(
                    self.catalog.file,
                    f"experiments.{self.name}",
                    f"{job.name!r} is deterministic and takes one seed; --seeds gave {len(seeds)}",
                )
            for seed in seeds if seeds is not None else cfg["seeds"]:
                run_cfg = {k: cfg[k] for k in ("system", "agent", "protocol", "grid")}
                run_cfg.update(
                    experiment=self.name, variant=v, profile=profile, seed=int(seed), code_version=job.version
                )
                run_cfg["inputs"] = {  # after the seed is set: a selection's seed names its candidates
                    f"{e}/{ev}/{s}": self.catalog[e].runs(profile, [s], [ev], execution)[0].id
                    for e, ev, s in job.requires(run_cfg)
                }
                if execution:
                    run_cfg["execution"] = execution
                out.append(RunSpec(config_hash(run_cfg), self.name, v, profile, int(seed), run_cfg))
        return out


EXECUTION_DEFAULTS = {"device": "cpu", "arithmetic": "native"}


def canonical_execution(execution: dict | None) -> dict:
    """``execution`` without the entries that hold their default, keys sorted ({} for a native CPU run)."""
    out = {}
    for k, v in sorted((execution or {}).items()):
        if k not in EXECUTION_DEFAULTS:
            raise ValueError(f"execution: unknown key {k!r} (expected {', '.join(EXECUTION_DEFAULTS)})")
        if v != EXECUTION_DEFAULTS[k]:
            out[k] = v
    return out


def _copy(value):
    """A copy of YAML data (mappings, lists, scalars): copy.deepcopy's result at a fraction of its cost."""
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value


def _deep_merge(base: dict, *overrides: dict) -> dict:
    """A fresh copy of ``base`` with each override laid over it in turn (mappings merge, anything else
    replaces). Laid over first and copied once: copying at each step was most of `spec.load`, where
    every variant resolves at every profile."""

    def overlay(under: dict, over: dict) -> dict:
        out = dict(under)
        for k, v in over.items():
            out[k] = overlay(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
        return out

    for override in overrides:
        base = overlay(base, override)
    return _copy(base)


def _leaf_paths(d: dict, prefix: tuple = ()) -> list[tuple]:
    out = []
    for k, v in d.items():
        if isinstance(v, dict):  # an empty mapping overrides nothing
            out.extend(_leaf_paths(v, prefix + (k,)))
        else:
            out.append(prefix + (k,))
    return out


def _has_path(d: Any, path: tuple) -> bool:
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return False
        d = d[k]
    return True


def _line_map(root: yaml.Node | None) -> dict[tuple, int]:
    """YAML path -> 1-based line, from the composed node tree (for error messages)."""
    lines: dict[tuple, int] = {}

    def walk(node, path, seen=frozenset()):
        if id(node) in seen:  # a recursive alias: _cycle reports it
            return
        seen = seen | {id(node)}
        lines[path] = node.start_mark.line + 1
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                k = key.value
                lines[path + (k,)] = key.start_mark.line + 1
                walk(value, path + (k,), seen)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                walk(item, path + (i,), seen)

    if root is not None:
        walk(root, ())
    return lines


def _cycle(data: Any, path: tuple = (), seen: frozenset = frozenset()) -> tuple | None:
    """The YAML path of a value that contains itself (a recursive alias), or None."""
    if isinstance(data, (dict, list)):
        if id(data) in seen:
            return path
        seen = seen | {id(data)}
        items = data.items() if isinstance(data, dict) else enumerate(data)
        for k, v in items:
            found = _cycle(v, path + (k,), seen)
            if found is not None:
                return found
    return None


def parse_seeds(value: Any) -> list[int]:
    """A list of ints, a count n (-> 0..n-1), or CLI text '0,1,2' / '0-4'. The empty list ``[]`` is a
    variant that does not run at a profile (e.g. the extra stage-1 seeds of Chapter 3 at smoke)."""
    if value == []:
        return []
    if isinstance(value, bool):
        raise FieldError(f"expected a list of seeds or a count, got {value!r}")
    if isinstance(value, int):
        if value < 1:
            raise FieldError(f"a seed count must be at least 1, got {value}")
        return list(range(value))
    if isinstance(value, str):
        seeds: list[int] = []
        for part in value.split(","):
            part = part.strip()
            try:
                if "-" in part[1:]:
                    lo, hi = part.split("-", 1)
                    if int(hi) < int(lo):
                        raise FieldError(f"the seed range {part!r} runs backwards; write it as '{hi}-{lo}'")
                    seeds.extend(range(int(lo), int(hi) + 1))
                else:
                    seeds.append(int(part))
            except ValueError:
                raise FieldError(f"expected seeds like '0,1,2' or '0-4', got {value!r}") from None
        return seeds
    if isinstance(value, list) and value and all(isinstance(s, int) and not isinstance(s, bool) for s in value):
        if len(set(value)) != len(value):
            raise FieldError(f"seeds repeat: {value}")
        return list(value)
    raise FieldError(f"expected a non-empty list of integer seeds or a count, got {value!r}")


def _grid_axis(spec: Any) -> list[float]:
    if isinstance(spec, list):
        if not spec or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec):
            raise FieldError(f"expected a non-empty list of numbers or {{start, stop, num}}, got {spec!r}")
        return [float(v) for v in spec]
    if isinstance(spec, dict):
        if set(spec) != {"start", "stop", "num"}:
            raise FieldError(f"expected exactly the keys start, stop, num, got {sorted(spec)}")
        num = spec["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise FieldError(f"num: expected a positive integer, got {num!r}")
        for k in ("start", "stop"):
            if isinstance(spec[k], bool) or not isinstance(spec[k], (int, float)):
                raise FieldError(f"{k}: expected a number, got {spec[k]!r}")
        return [float(v) for v in np.round(np.linspace(spec["start"], spec["stop"], num), 12)]
    raise FieldError(f"expected a list of numbers or {{start, stop, num}}, got {spec!r}")


class Catalog:
    """All experiments of one experiments.yaml, validated at load time."""

    def __init__(
        self,
        file: Path,
        data: Any,
        lines: dict[tuple, int],
        systems: dict[str, System] | None = None,
        algorithms: dict[str, type[Algorithm]] | None = None,
    ):
        """Validate ``data`` (read from ``file``, ``lines`` the YAML line of each path) against ``systems``
        and ``algorithms`` (default: the registered ones, envs/registry.py and algorithms/)."""
        self.file, self._lines = file, lines
        self.systems = SYSTEMS if systems is None else systems
        self.algorithms = ALGORITHMS if algorithms is None else algorithms
        self.experiments: dict[str, Experiment] = {}
        if not isinstance(data, dict):
            raise self._error((), "expected a mapping with the keys 'version' and 'experiments'")
        for key in data:
            if key not in ("version", "experiments"):
                raise self._error((key,), "unknown key; expected 'version' or 'experiments'")
        if data.get("version", 1) != 1:
            raise self._error(("version",), f"this ctlrl reads version 1, got {data.get('version')!r}")
        exps = data.get("experiments")
        if not isinstance(exps, dict) or not exps:
            raise self._error(("experiments",), "expected a mapping of experiment names to experiments")
        for name, body in exps.items():
            self.experiments[name] = self._load_experiment(name, body)
        for exp in self.experiments.values():  # every variant at every profile must resolve
            for v in exp.variant_names:
                for p in PROFILES:
                    cfg = exp.resolve(v, p)
                    for e, ev, _ in self.algorithms[cfg["agent"]["algo"]].requires(cfg):
                        if e not in self.experiments or ev not in self.experiments[e].variant_names:
                            raise self._error(
                                self._origin(exp, v, p, ("agent", "params")),
                                f"needs the runs of {e}/{ev}, which experiments.yaml does not define",
                            )

    # -- errors -------------------------------------------------------------------------
    def _error(self, path: tuple, message: str) -> SpecError:
        line = None
        for n in range(len(path), -1, -1):
            if path[:n] in self._lines:
                line = self._lines[path[:n]]
                break
        return SpecError(self.file, ".".join(map(str, path)), message, line)

    # -- loading ------------------------------------------------------------------------
    def _load_experiment(self, name: str, body: Any) -> Experiment:
        at = ("experiments", name)
        if not isinstance(body, dict):
            raise self._error(at, "expected a mapping")
        for key in body:
            if key not in EXPERIMENT_KEYS:
                raise self._error(at + (key,), "unknown key; expected one of: " + ", ".join(EXPERIMENT_KEYS))
        for key in ("system", "agent", "protocol", "seeds"):
            if key not in body:
                raise self._error(at, f"missing required key {key!r} ({EXPERIMENT_KEYS[key]})")
        desc = body.get("description", "")
        if not isinstance(desc, str):
            raise self._error(at + ("description",), "expected a string")
        figs = body.get("figures", [])
        if not isinstance(figs, list) or not all(isinstance(f, (str, int, float)) for f in figs):
            raise self._error(at + ("figures",), "expected a list of figure numbers such as ['3.4', '3.6']")
        label = body.get("label", "")
        if not isinstance(label, str):
            raise self._error(at + ("label",), "expected a string")
        variants = body.get("variants") or {}
        if not isinstance(variants, dict):
            raise self._error(at + ("variants",), "expected a mapping of variant names to overrides")
        labels, variant_figs, overrides, variant_profiles = {}, {}, {}, {}
        for v, over in variants.items():
            if not isinstance(over, dict):
                raise self._error(at + ("variants", v), "expected a mapping of overrides")
            for key in over:
                if key not in METHOD_KEYS and key not in VARIANT_LABEL_KEYS:
                    raise self._error(
                        at + ("variants", v, key),
                        "a variant may override only: "
                        + ", ".join(METHOD_KEYS)
                        + "; and name its "
                        + ", ".join(VARIANT_LABEL_KEYS),
                    )
            if not isinstance(over.get("label", ""), str):
                raise self._error(at + ("variants", v, "label"), "expected a string")
            vf = over.get("figures", [])
            if not isinstance(vf, list) or not all(isinstance(f, (str, int, float)) for f in vf):
                raise self._error(at + ("variants", v, "figures"), "expected a list of figure numbers such as ['3.7']")
            if "label" in over:
                labels[v] = over["label"]
            if "figures" in over:
                variant_figs[v] = [str(f) for f in vf]
            vp = over.get("profiles") or {}
            if not isinstance(vp, dict) or not all(p in PROFILES and isinstance(o, dict) for p, o in vp.items()):
                raise self._error(
                    at + ("variants", v, "profiles"), f"expected a mapping of {' / '.join(PROFILES)} to size overrides"
                )
            if vp:
                variant_profiles[v] = vp
            overrides[v] = {k: val for k, val in over.items() if k in METHOD_KEYS}  # a new mapping: YAML aliases share
        profiles = body.get("profiles") or {}
        if not isinstance(profiles, dict):
            raise self._error(at + ("profiles",), "expected a mapping of smoke / quick / paper overrides")
        for p, over in profiles.items():
            if p not in PROFILES:
                raise self._error(at + ("profiles", p), f"unknown profile; expected one of: {', '.join(PROFILES)}")
            if over is None:
                profiles[p] = {}
            elif not isinstance(over, dict):
                raise self._error(at + ("profiles", p), "expected a mapping of size overrides")
        base = {k: body[k] for k in METHOD_KEYS if k in body}
        exp = Experiment(
            name,
            desc,
            [str(f) for f in figs],
            base,
            overrides,
            profiles,
            self,
            label,
            labels,
            variant_figs,
            variant_profiles,
        )
        for p, over in profiles.items():
            self._check_profile_sizes(exp, p, over)
        for v, vp in variant_profiles.items():
            for p, over in vp.items():
                self._check_profile_sizes(exp, p, over, ("variants", v))
        return exp

    def _size_paths(self, merged: dict) -> set[tuple]:
        agent = merged.get("agent")
        name = agent.get("algo") if isinstance(agent, dict) else None
        algo = self.algorithms.get(name) if isinstance(name, str) else None
        sizes: set[tuple] = {("seeds",)}
        if algo is not None:
            sizes |= {("protocol", k) for k, f in algo.protocol.items() if f.size}
            sizes |= {("agent", "params", k) for k, f in algo.params.items() if f.size}
        sizes |= {("grid", axis, "num") for axis in (merged.get("grid") or {})}
        return sizes

    def _check_profile_sizes(self, exp: Experiment, profile: str, override: dict, under: tuple = ()) -> None:
        sizes = self._size_paths(exp.base)
        for path in _leaf_paths(override):
            if path not in sizes:
                allowed = ", ".join(".".join(s) for s in sorted(sizes))
                raise self._error(
                    ("experiments", exp.name) + under + ("profiles", profile) + path,
                    f"a profile may change only sizes ({allowed}); '{'.'.join(path)}' would change the method",
                )

    def _origin(self, exp: Experiment, variant: str, profile: str, rel: tuple) -> tuple:
        at = ("experiments", exp.name)
        if _has_path(exp.overrides, rel):
            return ("--set", exp.name) + rel
        if _has_path(exp.variant_profiles.get(variant, {}).get(profile, {}), rel):
            return at + ("variants", variant, "profiles", profile) + rel
        if _has_path(exp.profiles.get(profile, {}), rel):
            return at + ("profiles", profile) + rel
        if _has_path(exp.variants.get(variant, {}), rel):
            return at + ("variants", variant) + rel
        return at + rel

    def _resolve(self, exp: Experiment, variant: str, profile: str) -> dict:
        if profile not in PROFILES:
            raise SpecError(self.file, "", f"unknown profile {profile!r}; expected one of: {', '.join(PROFILES)}")
        merged = _deep_merge(
            exp.base,
            exp.variants.get(variant, {}),
            exp.profiles.get(profile, {}),
            exp.variant_profiles.get(variant, {}).get(profile, {}),
            exp.overrides,
        )

        def fail(rel: tuple, msg: str):
            return self._error(self._origin(exp, variant, profile, rel), msg)

        out: dict[str, Any] = {}
        for block, id_key, registry, kind in (
            ("system", "name", self.systems, "system"),
            ("agent", "algo", self.algorithms, "algorithm"),
        ):
            body = merged.get(block)
            if not isinstance(body, dict):
                raise fail((block,), f"expected a mapping with '{id_key}' and 'params'")
            for key in body:
                if key not in (id_key, "params"):
                    raise fail((block, key), f"unknown key; expected '{id_key}' or 'params'")
            ident = body.get(id_key)
            if not isinstance(ident, str) or ident not in registry:
                raise fail((block, id_key), f"unknown {kind} {ident!r}; known: {', '.join(sorted(registry))}")
            try:
                params = resolve_params(registry[ident].params, body.get("params") or {}, "params")
            except FieldError as err:
                raise fail((block, *err.path.split(".")), err.message) from None
            out[block] = {id_key: ident, "params": params}
        algo = self.algorithms[out["agent"]["algo"]]
        system = self.systems[out["system"]["name"]]
        if algo.systems is not None and system.name not in algo.systems:
            raise fail(
                ("agent", "algo"),
                f"algorithm {algo.name!r} runs on {', '.join(algo.systems)}, not on system {system.name!r}",
            )
        try:
            out["protocol"] = resolve_params(algo.protocol, merged.get("protocol") or {}, "protocol")
        except FieldError as err:
            raise fail(tuple(err.path.split(".")) if err.path else (), err.message) from None
        grid = merged.get("grid") or {}
        if not isinstance(grid, dict):
            raise fail(("grid",), "expected a mapping of axis names to values")
        out["grid"] = {}
        for axis, spec in grid.items():
            if axis not in system.grid_axes:
                raise fail(
                    ("grid", axis),
                    f"system {system.name!r} cannot sweep {axis!r}; "
                    f"grid axes: {', '.join(system.grid_axes) or '(none)'}",
                )
            try:
                out["grid"][axis] = _grid_axis(spec)
            except FieldError as err:
                raise fail(("grid", axis), str(err)) from None
        try:
            out["seeds"] = parse_seeds(merged.get("seeds"))
        except FieldError as err:
            raise fail(("seeds",), str(err)) from None
        if algo.deterministic and len(out["seeds"]) > 1:
            raise fail(
                ("seeds",),
                f"{algo.name!r} is deterministic (every seed would compute the same numbers): "
                f"give one seed, e.g. seeds: [0]",
            )
        try:
            algo.check_config(out)
        except FieldError as err:
            raise fail(tuple(err.path.split(".")) if err.path else (), err.message) from None
        return out

    # -- lookup -------------------------------------------------------------------------
    def __getitem__(self, name: str) -> Experiment:
        if name not in self.experiments:
            close = [n for n in self.experiments if name.split("-")[0] in n]
            hint = f"; did you mean: {', '.join(close)}" if close else ""
            raise SpecError(self.file, "experiments", f"no experiment named {name!r}{hint} (see 'ctlrl list')")
        return self.experiments[name]

    def __iter__(self):
        return iter(self.experiments.values())

    def feeding(self, figure: str) -> list[Experiment]:
        """The experiments figure ``figure`` draws, in the order experiments.yaml lists them."""
        return [exp for exp in self if exp.feeds(figure)]

    def dependencies(self, name: str) -> set[str]:
        """Experiments whose finished runs ``name`` loads (at any variant and profile)."""
        exp = self[name]
        out = set()
        for v in exp.variant_names:
            cfg = exp.resolve(v, "paper")
            out |= {e for e, _, _ in self.algorithms[cfg["agent"]["algo"]].requires(cfg)}
        return out

    def ordered(self, names: list[str] | None = None) -> list[Experiment]:
        """The named experiments (all when None) in dependency order."""
        seen: list[str] = []

        def visit(n, path=()):
            if n in path:
                raise SpecError(self.file, f"experiments.{n}", f"depends on itself through {' -> '.join(path)}")
            for d in sorted(self.dependencies(n)):
                visit(d, path + (n,))
            if n not in seen:
                seen.append(n)

        for n in names if names is not None else list(self.experiments):
            visit(n)
        wanted = set(names) if names is not None else set(self.experiments)
        return [self[n] for n in seen if n in wanted]

    def overridden(self, names: list[str], settings: list[str]) -> Catalog:
        """A copy in which the named experiments take ``settings`` ('agent.params.actor_lr=3e-4', values read
        as experiments.yaml reads them) over every variant and profile; the run ids follow, as for any setting.
        A malformed setting is a UsageError naming it; an unknown key fails when a run resolves, naming it."""
        from copy import copy

        nested: dict = {}
        for item in settings:
            key, eq, text = item.partition("=")
            path = tuple(key.strip().split("."))
            if not eq or not all(path) or path[0] not in ("system", "agent", "protocol", "grid"):
                raise UsageError(
                    f"--set {item!r}: expected KEY=VALUE with KEY under system, agent, protocol or grid "
                    "(e.g. agent.params.actor_lr=3e-4)"
                )
            at = nested
            for part in path[:-1]:
                at = at.setdefault(part, {})
                if not isinstance(at, dict):
                    raise UsageError(f"--set {item!r}: {key} is set twice")
            at[path[-1]] = yaml.load(text, Loader=_Loader) if text.strip() else ""
        out = copy(self)
        out.experiments = dict(self.experiments)
        for name in names:
            exp = out.experiments[name] = replace(self[name], overrides=nested, catalog=out)
            for v in exp.variant_names:  # every variant at every profile must still resolve
                for p in PROFILES:
                    try:
                        exp.resolve(v, p)
                    except SpecError as err:
                        where = err.path.removeprefix(f"--set.{name}.")
                        raise UsageError(f"--set {where}: {err.message} (experiment {name}, variant {v})") from None
        return out

    def select(
        self,
        names: list[str],
        profile: str,
        seeds: list[int] | None = None,
        variants: list[str] | None = None,
        with_dependencies: bool = True,
        execution: dict | None = None,
    ) -> list[list[RunSpec]]:
        """The runs of the named experiments (only ``seeds`` / ``variants`` when given; with several
        experiments each takes the variants it has) and, ``with_dependencies``, the runs whose final
        checkpoints they load, at the same profile; in stages, each loading only from earlier ones."""
        named = [self[n] for n in dict.fromkeys(names)]
        for v in variants or []:
            if not any(v in exp.variant_names for exp in named):
                raise SpecError(self.file, "", f"no experiment named here has a variant {v!r}")
        wanted: dict[str, list[RunSpec]] = {}
        for exp in named:
            mine = [v for v in variants if v in exp.variant_names] if variants else None
            if variants and mine == []:
                raise SpecError(
                    self.file,
                    f"experiments.{exp.name}",
                    f"none of {', '.join(variants)} is a variant of {exp.name} ({', '.join(exp.variant_names)})",
                )
            wanted[exp.name] = exp.runs(profile, seeds, mine, execution)
        todo = [s for specs in wanted.values() for s in specs] if with_dependencies else []
        while todo:
            spec = todo.pop()
            for e, v, seed in spec.algorithm.requires(spec.config):
                have = wanted.setdefault(e, [])
                new = [d for d in self[e].runs(profile, [seed], [v], execution) if d.id not in {h.id for h in have}]
                have.extend(new)
                todo.extend(new)
        return [[s for exp in stage for s in wanted[exp.name]] for stage in self.stages(list(wanted))]

    def stages(self, names: list[str] | None = None) -> list[list[Experiment]]:
        """The named experiments in stages: each depends only on experiments of earlier stages
        (or on ones not named, whose runs must exist already), so one stage runs as one plan."""
        order = self.ordered(names)
        wanted = {e.name for e in order}
        level: dict[str, int] = {}
        for exp in order:  # dependencies come first in ``order``
            level[exp.name] = 1 + max((level[d] for d in self.dependencies(exp.name) if d in wanted), default=-1)
        out: list[list[Experiment]] = [[] for _ in range(1 + max(level.values(), default=-1))]
        for exp in order:
            out[level[exp.name]].append(exp)
        return out


_BaseLoader: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_BaseLoader):
    """SafeLoader (libyaml's when PyYAML has it: 3x faster) that also reads 3e-4 as a float (YAML 1.2),
    not as the string '3e-4' (YAML 1.1)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                  |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                  |\.[0-9_]+(?:[eE][-+][0-9]+)?
                  |[-+]?\.(?:inf|Inf|INF)
                  |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def default_experiments_file() -> Path:
    """experiments.yaml in the working directory, else the copy shipped inside the package."""
    local = Path("experiments.yaml")
    if local.is_file():
        return local
    return Path(str(resources.files("ctlrl") / "experiments.yaml"))


def load(
    path: str | Path | None = None,
    systems: dict[str, System] | None = None,
    algorithms: dict[str, type[Algorithm]] | None = None,
) -> Catalog:
    """The catalog of ``path`` (default: the package's experiments.yaml) against ``systems`` and ``algorithms``
    (default: the registered ones); SpecError naming the key when invalid."""
    file = Path(path) if path is not None else default_experiments_file()
    try:
        text = file.read_text()
    except OSError as err:
        raise SpecError(file, "", f"cannot read experiments file: {err.strerror}") from None
    loader = _Loader(text)
    try:  # parsed once: the node tree gives the lines, the same tree the data
        root = loader.get_single_node()
        data = loader.construct_document(root) if root is not None else None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        raise SpecError(
            file, "", f"not valid YAML: {getattr(err, 'problem', err)}", mark.line + 1 if mark else None
        ) from None
    finally:
        loader.dispose()
    lines = _line_map(root)
    loop = _cycle(data)
    if loop is not None:
        raise SpecError(
            file, ".".join(map(str, loop)), "an alias refers to a mapping that contains it (a loop)", lines.get(loop)
        )
    return Catalog(file, data, lines, systems, algorithms)
