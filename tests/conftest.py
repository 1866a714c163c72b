import os
import tempfile

import numpy as np
import pytest
from hypothesis import settings

# Property tests draw the same examples on every run (seeded): a CI failure reproduces locally.
# HYPOTHESIS_PROFILE=explore draws new ones.
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# Keep rendered URDFs of the test run out of the user's cache.
os.environ.setdefault("FIVEHAND_CACHE_DIR", tempfile.mkdtemp(prefix="fivehand-test-cache-"))
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def right_hand():
    import fivehand

    return fivehand.load_hand()


@pytest.fixture(scope="session")
def left_hand():
    import fivehand

    return fivehand.load_hand(side="left")


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_q(hand, rng, n=None):
    """Uniform random configurations within the joint limits, (n, 25) or (25,)."""
    size = (hand.nq,) if n is None else (n, hand.nq)
    return rng.uniform(hand.lower, hand.upper, size=size)


# -- slow tests ----------------------------------------------------------------------------------------------------
# `make test` runs the suite without the tests marked `slow` (a few minutes on 2 cores); `make test-slow` runs only
# them and CI (.ci/run) runs both. Besides the tests marked in their files (@pytest.mark.slow), these take
# more than ~3 s each on a 2-core machine (pytest --durations): end-to-end runs of several processes, Monte Carlo
# references, large hypothesis searches, MuJoCo runs. Listed here by test name (every parametrisation, or one
# given by its id) so that the files stay as they are.
SLOW_TESTS = {
    "test_hostile_runs.py": {
        "test_a_second_run_or_resume_on_a_folder_in_use_is_refused_naming_the_holder",
        "test_results_csv_is_byte_identical_across_processes_and_hash_seeds",
        "test_a_killed_run_releases_its_folder_and_resume_loses_nothing",
        "test_two_fresh_starts_into_one_folder_run_each_job_once",
    },
    "test_readme.py": {"test_readme_example_runs[README.md:block2]"},
    "test_sim.py": {
        "test_simulate_prints_the_six_pulls_and_writes_a_replay",
        "test_a_non_convex_mesh_becomes_pieces_of_its_own_surface_spanning_no_hole",
        "test_simulate_in_a_job_file_adds_the_hold_columns_and_keeps_old_job_ids",
    },
    "test_design_opposition.py": {
        "test_hands_built_to_fail_fail_and_those_the_oracle_reaches_pass",
        "test_opposition_volume_agrees_with_monte_carlo",
        "test_a_shorter_thumb_scores_lower",
    },
    "test_hostile_inputs.py": {
        "test_fuzzed_grasp_documents_are_refused_in_one_line_or_analysed_correctly",
        "test_devices_fifos_and_directories_are_refused_without_reading",
        "test_alias_bombs_stay_small_in_a_child",
        "test_fuzzed_job_files_are_refused_in_one_line_or_valid",
    },
    "test_design_run.py": {
        "test_the_optimiser_finds_a_known_optimum_beyond_the_noise",
        "test_a_dask_cluster_gives_the_local_rows",
        "test_a_killed_sweep_loses_no_finished_hand_and_resumes_to_the_same_rows",
    },
    "test_workspace_cli.py": {"test_uniform_run_is_seeded_and_left_mirrors_right"},
    "test_mesh_width.py": {"test_min_width_of_a_fine_mesh_is_its_thinnest_extent"},
    "test_batch_e2e.py": {"test_dask_cluster_on_localhost_gives_the_local_results"},
    "test_grasp_random.py": {"test_rigid_motion_general", "test_force_closure_and_epsilon_match_references"},
    "test_opposition.py": {"test_thumb_meets_every_fingertip_in_front_of_the_palm_and_never_behind_the_wrist"},
    "test_report_synthesis.py": {"test_missing_results_is_a_clear_error"},
    "test_synthesis.py": {"test_a_job_does_not_depend_on_the_jobs_run_before_it"},
    "test_mesh_surface.py": {
        "test_capsule_distances_bracket_trimesh",
        "test_synthesised_grasps_touch_the_real_surface",
    },
    "test_hand_size_measures.py": {"test_pad_gap_is_the_largest_gap_between_pad_surfaces"},
    "test_viewer_cli.py": {"test_port_in_use_exits_2"},
}


def pytest_collection_modifyitems(config, items):
    for item in items:
        names = SLOW_TESTS.get(item.path.name, ())
        if item.name in names or item.originalname in names:
            item.add_marker(pytest.mark.slow)
