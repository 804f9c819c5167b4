"""What identifies a run: the hash of its resolved config (the run id) and of what it computes (the work key)."""

from __future__ import annotations

import hashlib
import json

from .schema import declared


def _without_added_defaults(config: dict) -> dict:
    """The config less the agent and system parameters declared ``added`` (schema.Field) that hold their
    default: a key added to an algorithm or a system after runs were stored leaves those runs' ids (and
    work keys) as they were. An algorithm or system that is not declared raises (schema.declared)."""
    out = config
    for key, name_key in (("agent", "algo"), ("system", "name")):
        block = config.get(key)
        if not isinstance(block, dict) or not isinstance(block.get("params"), dict):
            continue
        schema = declared(key, block[name_key])
        params = {
            k: v for k, v in block["params"].items() if not (k in schema and schema[k].added and v == schema[k].default)
        }
        if len(params) != len(block["params"]):
            out = {**out, key: {**block, "params": params}}
    return out


def config_hash(config: dict) -> str:
    """sha256 of the canonical JSON of a resolved run config (first 16 hex digits)."""
    text = json.dumps(_without_added_defaults(config), sort_keys=True, separators=(",", ":"), default=float)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


LABELS = ("experiment", "variant", "profile")


def work_key(config: dict) -> str:
    """The hash of what a run computes: its config without the labels naming it.

    Two runs with the same work key (e.g. chapter5-td3/taud-mdp and chapter5-preprocess-td3/with,
    or a profile that equals another) compute the same numbers; the runner copies the finished one.
    """
    return config_hash({k: v for k, v in config.items() if k not in LABELS})
