"""The published data shipped with the package, and the per-curve comparison on known curves."""

import math

import pandas as pd
import pytest

from swarm_abm import paper, published


def test_every_file_the_catalogue_names_is_shipped():
    files = set(published.load()["file"])
    assert len(files) == 51
    for name, figure in paper.FIGURES.items():
        assert set(figure.published) <= files, name


def test_a_series_is_the_file_name_without_the_metric_word():
    assert published.series_of("50agents_ne_k5_v15_score_e10.csv") == "50agents_ne_k5_v15_e10"
    assert published.series_of("50agents_ne_k5_v15_engagement.csv") == "50agents_ne_k5_v15"
    assert published.n_local_of("density_e10_localn16", 6) == 16


def test_published_files_read_as_runs_with_their_families_kept_apart():
    runs = published.as_runs(["50agents_ne_k5_v15_score.csv", "50agents_ne_k5_v15_score_e10.csv"])
    assert set(runs["series"]) == {"50agents_ne_k5_v15"}  # the first listed wins
    assert len(runs) == 125 and runs["xi"].notna().all()
    sweeps = published.as_runs(paper.FIGURES["fig4"].published)
    assert sweeps.loc[sweeps["sweep"] == "k_nm", "L"].nunique() == 3


def test_mad_over_all_points_and_over_the_transition_of_a_density_curve():
    rho = [0.001, 0.01, 0.1, 1.0]
    theirs = pd.DataFrame({"rho": rho, "xi": [0.0, 0.3, 0.8, 1.0], "theta": [1, 0.8, 0.6, 0.5]})
    ours = theirs.assign(xi=[0.0, 0.5, 0.7, 1.0], theta=[1, 0.8, 0.6, 0.4])
    out = published.compare_curve(ours, theirs, "rho")
    assert out["xi_mad"] == pytest.approx(0.3 / 4)
    assert out["xi_mad_transition"] == pytest.approx(0.15)  # rho = 0.01 and 0.1
    assert out["theta_mad"] == pytest.approx(0.1 / 4)
    assert out["theta_mad_transition"] == 0.0
    assert (out["points"], out["transition_points"]) == (4, 2)


def test_mad_along_k_uses_the_k_both_curves_have_and_the_optimum_breaks_ties_low():
    theirs = pd.DataFrame({"k": [1, 2, 3], "xi": [0.2, 0.6, 0.6], "theta": [0.9, 0.7, 0.5]})
    ours = pd.DataFrame({"k": [2, 3, 4], "xi": [0.5, 0.7, 0.9], "theta": [0.7, 0.5, 0.3]})
    out = published.compare_curve(ours, theirs, "k")
    assert out["xi_mad"] == pytest.approx(0.1) and out["points"] == 2
    assert published.optimum(theirs) == (2, 0.6, 0.7)
    assert published.optimum(ours) == (4, 0.9, 0.3)
    assert math.isnan(published.compare_curve(ours, theirs.iloc[:0], "k")["xi_mad"])


def test_published_runs_carry_delta_rho_as_rho_local_minus_rho():
    runs = published.as_runs(["50agents_ne_k15_v15_density.csv"])
    assert len(runs) > 100 and (runs["replicate"] == 0).all()
    assert runs["delta_rho"].to_numpy() == pytest.approx(
        (runs["rho_local"] - runs["rho"]).to_numpy()
    )
    assert (runs["rho"] == runs["N"] / runs["L"] ** 2).all()


def test_along_k_compares_only_the_k_both_have_never_interpolating():
    theirs = pd.DataFrame({"k": [1, 3], "xi": [0.2, 0.6], "theta": [0.9, 0.5]})
    ours = pd.DataFrame({"k": [2], "xi": [0.4], "theta": [0.7]})
    out = published.compare_curve(ours, theirs, "k")
    assert out["points"] == 0 and math.isnan(out["xi_mad"])
    one = published.compare_curve(ours, theirs.assign(k=[2, 5]), "k")
    assert one["points"] == 1 and one["xi_mad"] == pytest.approx(0.2)
    alone = published.compare_curve(ours, theirs.iloc[:1].assign(k=[2]), "k")
    assert alone["points"] == 1 and alone["xi_mad"] == pytest.approx(0.2)


def test_a_density_curve_is_compared_only_inside_the_published_range():
    theirs = pd.DataFrame({"rho": [0.001, 0.01, 0.1], "xi": [0.1, 0.5, 0.95], "theta": [1, 1, 1]})
    ours = pd.DataFrame({"rho": [0.0005, 0.001, 0.1, 0.2], "xi": [0.0, 0.2, 0.9, 1.0]})
    out = published.compare_curve(ours, theirs, "rho")
    assert out["points"] == 2  # 0.0005 and 0.2 lie outside
    assert out["xi_mad"] == pytest.approx(0.075)
    # Xi = 0.1 exactly is in the transition; ours has no Theta: NaN, not an error.
    assert out["transition_points"] == 1
    assert math.isnan(out["theta_mad"])
    nothing = published.compare_curve(ours, theirs.iloc[:0], "rho")
    assert math.isnan(nothing["xi_mad"]) and nothing["points"] == 0
