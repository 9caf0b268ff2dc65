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
