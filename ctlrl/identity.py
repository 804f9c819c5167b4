"""What identifies a run: the hash of its resolved config (the run id) and of what it computes (the work key)."""
from __future__ import annotations

import hashlib
import json


def _without_added_defaults(config: dict) -> dict:
    """The config less the agent parameters declared ``added`` (schema.Field) that hold their default: a key
    added to an algorithm after runs were stored leaves those runs' ids (and work keys) as they were."""
    agent = config.get("agent")
    if not isinstance(agent, dict) or not isinstance(agent.get("params"), dict):
        return config
    from .jobs import ALGORITHMS  # here: jobs import identity

    job = ALGORITHMS.get(agent.get("algo"))
    schema = getattr(job, "params", {}) or {}
    params = {k: v for k, v in agent["params"].items()
              if not (k in schema and schema[k].added and v == schema[k].default)}
    return {**config, "agent": {**agent, "params": params}} if len(params) != len(agent["params"]) else config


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
