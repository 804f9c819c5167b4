"""``ctlrl run NAME --set KEY=VALUE``: a setting over every variant that enters the run id like any other,
and a key that is not a setting is refused, naming it, before anything is written."""

import pytest

from ctlrl import spec


def test_a_setting_enters_the_run_id_and_only_the_named_experiments_take_it():
    cat = spec.load()
    plain = cat["chapter4-pendulum-latest"].runs("smoke")
    changed = cat.overridden(["chapter4-pendulum-latest"], ["agent.params.actor_lr=3e-4"])
    runs = changed["chapter4-pendulum-latest"].runs("smoke")
    assert {r.id for r in runs}.isdisjoint(r.id for r in plain)
    assert all(r.config["agent"]["params"]["actor_lr"] == 3e-4 for r in runs)
    assert [r.id for r in changed["chapter4-lorenz-latest"].runs("smoke")] == [
        r.id for r in cat["chapter4-lorenz-latest"].runs("smoke")
    ]
    same = cat.overridden(["chapter4-pendulum-latest"], ["agent.params.actor_lr=1.0e-4"])  # its own value
    assert [r.id for r in same["chapter4-pendulum-latest"].runs("smoke")] == [r.id for r in plain]


@pytest.mark.slow
def test_a_setting_beats_the_profile(cli):
    result = cli("show", "chapter4-pendulum-latest", "--profile", "smoke", "--set", "protocol.steps=1200")
    assert result.exit_code == 0 and "steps: 1200" in result.output


@pytest.mark.slow
def test_run_stores_the_setting_under_its_own_run_id(cli):
    changed = spec.load().overridden(["chapter4-pendulum-latest"], ["agent.params.critic_lr=5e-4"])
    ids = {r.id for r in changed["chapter4-pendulum-latest"].runs("smoke", variants=["delays"])}
    result = cli(
        "run", "chapter4-pendulum-latest", "--profile", "smoke", "--variant", "delays", "-q",
        "--set", "agent.params.critic_lr=5e-4",
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    from ctlrl.store import Store

    stored = Store(cli.db)
    assert {r["id"] for r in stored.runs(status="finished")} == ids
    assert stored.runs()[0]["config"].count('"critic_lr": 0.0005') == 1


@pytest.mark.parametrize(
    ("setting", "named"),
    [
        ("agent.params.bogus=1", "agent.params.bogus: unknown key"),
        ("agent.params.actor_lr=abc", "agent.params.actor_lr: expected a number"),
        ("actor_lr=1", "expected KEY=VALUE"),
        ("agent.params.actor_lr", "expected KEY=VALUE"),
    ],
)
def test_a_bad_setting_exits_2_naming_it_and_writes_nothing(cli, setting, named):
    result = cli("run", "chapter4-pendulum-latest", "--profile", "smoke", "--set", setting)
    assert result.exit_code == 2 and named in result.output, result.output
    assert not cli.db.exists()
