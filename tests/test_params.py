import math

import pytest

from swarm_abm import Params, SwarmModel


def test_the_reference_preset_has_the_julia_files_constants():
    p = Params.preset("reference")
    assert (p.v_max, p.v_target, p.r_detect, p.memory) == (0.1, 0.15, 1.0, 20)
    assert (p.w, p.c, p.R_min, p.R_max, p.dR_explore, p.dR_track) == (2, 2, 2, 6, 0.1, 0.75)
    assert (p.d, p.n_local, p.waypoint_reach, p.waypoint_timeout, p.wall_margin) == (
        6,
        6,
        1.5,
        200,
        0.5,
    )
    assert p.strategy == "adaptive"


def test_paper_preset_has_the_printed_weights():
    p = Params.paper(k=7)
    assert (p.w, p.c, p.k) == (1.0, 0.5, 7)
    assert Params.paper() == Params.preset("reference", w=1.0, c=0.5)


def test_the_defaults_are_the_kfamily_preset_memoryless_trackers():
    assert Params.preset("kfamily") == Params()
    assert (Params().memory, Params().R_max) == (0, 7.0)
    assert Params.preset("kfamily", k=7).k == 7


def test_rho_is_n_over_l_squared():
    assert Params(N=40, L=20.0).rho == pytest.approx(40 / 400)


def test_params_are_frozen():
    with pytest.raises(AttributeError):
        Params().N = 3


BAD = [
    ({"N": 1}, "N", "1"),
    ({"N": 50.5}, "N", "50.5"),
    ({"N": True}, "N", "True"),
    ({"k": 0}, "k", "0"),
    ({"k": 50}, "k", "50"),
    ({"k": 2.5}, "k", "2.5"),
    ({"L": 1.0}, "L", "1.0"),
    ({"L": -3.0}, "L", "-3.0"),
    ({"v_max": -0.1}, "v_max", "-0.1"),
    ({"v_target": -1.0}, "v_target", "-1.0"),
    ({"memory": -1}, "memory", "-1"),
    ({"L": math.nan}, "L", "nan"),
    ({"w": math.inf}, "w", "inf"),
    ({"c": -math.inf}, "c", "-inf"),
    ({"r_detect": math.nan}, "r_detect", "nan"),
    ({"strategy": "greedy"}, "strategy", "greedy"),
    ({"R_max": 1.0}, "R_max", "1.0"),
    ({"n_local": 0}, "n_local", "0"),
    ({"d": 0}, "d", "0"),
    ({"L": "ten"}, "L", "ten"),
]


@pytest.mark.parametrize(("changes", "name", "shown"), BAD, ids=[b[1] + "=" + b[2] for b in BAD])
def test_bad_parameter_raises_a_clear_value_error(changes, name, shown):
    with pytest.raises(ValueError) as info:
        Params(**changes)
    message = str(info.value)
    assert message.startswith(f"{name}: got ")
    assert shown in message
    assert "expected" in message


def test_model_validates_through_params():
    with pytest.raises(ValueError, match=r"^k: got 20, expected an integer in 1..N-1 = 1..19"):
        SwarmModel(N=20, k=20)


@pytest.mark.parametrize(
    ("options", "name"),
    [
        ({"engine": "gpu"}, "engine"),
        ({"steps": -1}, "steps"),
        ({"collect_every": 0}, "collect_every"),
    ],
)
def test_model_run_options_are_validated(options, name):
    with pytest.raises(ValueError, match=rf"^{name}: got "):
        SwarmModel(**options)


def test_command_line_values_change_the_preset_and_keep_the_rest(capsys):
    from swarm_abm import simulate
    from swarm_abm.__main__ import main

    argv = ["--preset", "paper", "--c", "1.5", "--L", "6", "--steps", "300", "--seed", "2"]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    summaries = {
        name: simulate(p, 300, 2)
        for name, p in {
            "paper preset, c given": Params.paper(c=1.5, L=6.0),  # what the command asks for
            "paper preset": Params.paper(L=6.0),
            "reference preset, c given": Params(c=1.5, L=6.0),
        }.items()
    }
    theta = {name: f"theta        {s['theta']:.6g}" for name, s in summaries.items()}
    assert len(set(theta.values())) == 3, "the three settings should give three runs"
    assert [name for name, line in theta.items() if line in printed] == ["paper preset, c given"]


@pytest.mark.parametrize(
    "argv", [["--k", "60"], ["--bogus"], ["--strategy", "greedy"], ["--N", "x"], ["--steps", "0"]]
)
def test_command_line_errors_are_one_line_with_status_2(argv, capsys):
    from swarm_abm.__main__ import main

    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m swarm_abm: error: ")


def test_every_parameter_is_an_option_of_both_command_lines():
    import argparse

    from swarm_abm.cli import add_parameters
    from swarm_abm.params import describe

    parser = argparse.ArgumentParser()
    add_parameters(parser, {int: int, float: float})
    options = {a.dest for a in parser._actions} - {"help"}
    assert options == {spec.name for spec in describe()}


def test_every_parameter_is_described_with_its_bounds_and_strategies():
    from swarm_abm.params import PARAMETERS, STRATEGY

    for spec in PARAMETERS.values():
        assert spec.meaning and spec.allowed()
        assert set(spec.strategies) <= set(STRATEGY)
    # (a strategy added later may read them too)
    assert {"adaptive", "adaptive_k"} <= set(PARAMETERS["memory"].strategies)
    assert "baseline" not in PARAMETERS["memory"].strategies
    assert PARAMETERS["theta_target"].strategies[:1] == ("adaptive_k",)
    assert "adaptive" not in PARAMETERS["theta_target"].strategies
    assert PARAMETERS["N"].default == Params.N


def test_the_model_signature_lists_every_parameter_with_its_default():
    import inspect

    from swarm_abm.params import PARAMETERS

    signature = inspect.signature(SwarmModel).parameters
    for spec in PARAMETERS.values():
        assert signature[spec.name].default == spec.default
    assert SwarmModel(Params(N=12, k=3), L=8.0).params == Params(N=12, k=3, L=8.0)
    with pytest.raises(TypeError, match="not a parameter: Nn"):
        SwarmModel(Nn=3)


def test_an_optional_float_parameter_is_checked_and_is_an_option_that_takes_none():
    import argparse
    import dataclasses

    from swarm_abm.cli import add_parameters
    from swarm_abm.params import param, spec_of

    @dataclasses.dataclass(frozen=True)
    class Extra:
        delay: float | None = param(None, "a pause before the start (none: no pause)", low=0)

    (field,) = dataclasses.fields(Extra)
    spec = spec_of(field, float | None)
    assert (spec.kind, spec.optional) == (float, True)
    spec.check_type(None)
    spec.check_type(1.5)
    with pytest.raises(ValueError, match="delay: got 'soon', expected a number"):
        spec.check_type("soon")
    with pytest.raises(ValueError, match="expected a number >= 0, or none"):
        spec.check_value(Extra(-1.0))
    parser = argparse.ArgumentParser()
    add_parameters(parser, {float: float}, specs=[spec], base=Extra())
    assert vars(parser.parse_args(["--delay", "2.5"])) == {"delay": 2.5}
    assert vars(parser.parse_args(["--delay", "none"])) == {"delay": None}
    assert "Default: none." in parser.format_help()


def test_a_parameter_of_another_kind_is_refused_when_it_is_declared():
    from swarm_abm.params import kind_of

    assert kind_of(int | None) == (int, True) and kind_of(str) == (str, False)
    with pytest.raises(TypeError, match="int, float or str"):
        kind_of(list[int])


def test_every_help_line_is_sentences_with_the_preset_in_uses_values():
    from swarm_abm.__main__ import PROG  # noqa: F401  (the command whose help this is)
    from swarm_abm.cli import help_text
    from swarm_abm.params import PARAMETERS

    for preset in ("kfamily", "reference"):
        p = Params.preset(preset)
        for spec in PARAMETERS.values():
            text = help_text(spec, getattr(p, spec.name))
            assert text[0].isupper() and text.endswith("."), text
            assert " = " not in text and "None" not in text, text
    memory = PARAMETERS["memory"]
    assert help_text(memory, Params.preset("reference").memory).endswith("Default: 20.")
    # a strategy's own default follows the field's (law_feedback_k's are the adopted rule's)
    theta = help_text(PARAMETERS["theta_target"], Params().theta_target)
    assert theta.endswith("Default: 0.55 (law_feedback_k: 0.771972).")
    ceiling = help_text(PARAMETERS["k_ceiling"], Params().k_ceiling)
    assert ceiling.endswith("Default: fraction (law_feedback_k: plateau).")
