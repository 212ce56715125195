"""Closed-form front kinematics: profiles, front speed, sweep time, water table, conservation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liqsim.front.theory import Profile, trajectory

H, PHI0, DPHI, U = 5.0, 0.40, 0.004, 4.8e-4
PHI_C = PHI0 - DPHI
U_FRONT = (1 - PHI0) / DPHI * U  # docs/physics.md §4


def test_profile_cumulative_split_merge():
    prof = Profile.uniform(2.0, 0.4).split(0.5).split(1.5)
    assert prof.edges.tolist() == [0.0, 0.5, 1.5, 2.0]
    assert prof.total_solid == pytest.approx(1.2, rel=1e-15)
    assert prof.cumulative(np.array([1.0, 3.0, -1.0])).tolist() == pytest.approx([0.6, 1.2, 0.0])
    merged = prof.merged()
    assert merged.edges.tolist() == [0.0, 2.0] and merged.porosity.tolist() == [0.4]
    assert prof.split(0.5) is prof  # existing edge: no-op
    assert prof.porosity_at(1.0) == 0.4


def test_single_layer_front_speed_and_sweep():
    traj = trajectory(Profile.uniform(H, PHI0), 0.0, PHI_C, U, None)
    tau = np.array([0.0, 10.0, 20.0])
    # exact to rounding: the kinematics are linear in time
    assert traj.front(tau) == pytest.approx(U_FRONT * tau, rel=1e-12, abs=1e-15)
    assert traj.surface(tau) == pytest.approx(H - U * tau, rel=1e-14)
    # the front meets the settling surface at H (1 - phi0)/(1 - phi_c)
    final = H * (1 - PHI0) / (1 - PHI_C)
    assert traj.tau_full == pytest.approx((H - final) / U, rel=1e-12)
    assert traj.front(np.array([traj.tau_full]))[0] == pytest.approx(final, rel=1e-12)
    assert traj.tau_compaction_end == traj.tau_full
    end = traj.profile_at(traj.tau_full)
    assert end.edges.tolist() == pytest.approx([0.0, final], rel=1e-12)
    assert end.porosity.tolist() == pytest.approx([PHI_C], rel=1e-14)


def test_front_from_z0_leaves_base_untouched():
    z0 = 1.0
    traj = trajectory(Profile.uniform(H, PHI0).split(z0), z0, PHI_C, U, None)
    prof = traj.profile_at(10.0)
    assert prof.edges.tolist() == pytest.approx([0.0, z0, z0 + U_FRONT * 10.0, H - U * 10.0])
    assert prof.porosity.tolist() == pytest.approx([PHI0, PHI_C, PHI0])


def test_water_table_times_match_physics():
    """docs/physics.md §4: water at the surface after (H − WL0)/(u_fz + u_szC); front meets the
    water level after (WL0 − z0)/(u_front − u_fz)."""
    u_fz = (1 - PHI0) / PHI0 * U
    for wl in (3.0, 4.99):
        traj = trajectory(Profile.uniform(H, PHI0), 0.0, PHI_C, U, wl)
        t_surface = (H - wl) / (u_fz + U)
        t_meet = wl / (U_FRONT - u_fz)
        assert traj.tau_water_at_surface == pytest.approx(t_surface, rel=1e-12)
        if t_meet < t_surface:
            assert traj.tau_front_meets_water == pytest.approx(t_meet, rel=1e-12)
        else:  # no water table left to meet once the water is at the surface
            assert traj.tau_front_meets_water == math.inf
        assert traj.tau_compaction_end == pytest.approx(min(t_meet, t_surface), rel=1e-12)
        t = 0.5 * traj.tau_compaction_end
        assert traj.water(np.array([t]))[0] == pytest.approx(wl + u_fz * t, rel=1e-12)


def test_water_below_front_start_means_no_compaction():
    traj = trajectory(Profile.uniform(H, PHI0).split(2.0), 2.0, PHI_C, U, 1.5)
    assert traj.tau_front_meets_water == 0.0 and traj.tau_compaction_end == 0.0


def test_denser_material_is_crossed_at_once():
    """Material already at or below the event's phi_c is not compacted (a weaker shake)."""
    prof = Profile(np.array([0.0, 2.0, H]), np.array([0.39, PHI0]))
    traj = trajectory(prof, 0.0, 0.392, U, None)
    assert traj.tau[1] == 0.0  # the first segment takes no time
    assert traj.front(np.array([0.0]))[0] == pytest.approx(2.0)
    u_front = (1 - PHI0) / (PHI0 - 0.392) * U
    assert traj.front(np.array([5.0]))[0] == pytest.approx(2.0 + u_front * 5.0, rel=1e-12)


def test_recompaction_of_a_compacted_band_is_faster():
    """A stronger event compacts phi_c1 material to phi_c2 at (1-phi_c1)/(phi_c1-phi_c2) u."""
    phi_c1, phi_c2 = 0.396, 0.394
    prof = Profile(np.array([0.0, 2.0, H]), np.array([phi_c1, PHI0]))
    traj = trajectory(prof, 0.0, phi_c2, U, None)
    fast = (1 - phi_c1) / (phi_c1 - phi_c2) * U
    assert traj.front(np.array([1.0]))[0] == pytest.approx(fast * 1.0, rel=1e-12)
    slow = (1 - PHI0) / (PHI0 - phi_c2) * U
    t1 = traj.tau[1]
    z1 = traj.height[1]
    assert z1 == pytest.approx(2.0 * (1 - phi_c1) / (1 - phi_c2), rel=1e-12)
    assert traj.front(np.array([t1 + 2.0]))[0] == pytest.approx(z1 + slow * 2.0, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    cuts=st.lists(st.floats(0.05, 0.95), min_size=0, max_size=4, unique=True),
    pors=st.lists(st.floats(0.36, 0.45), min_size=5, max_size=5),
    z_start_frac=st.floats(0.0, 0.9),
    phi_c=st.floats(0.35, 0.44),
    tau_frac=st.floats(0.0, 1.0),
    water_frac=st.one_of(st.none(), st.floats(0.2, 0.99)),
)
def test_solid_is_conserved_and_state_matches_fields(
    cuts, pors, z_start_frac, phi_c, tau_frac, water_frac
):
    """For any layered profile: solid volume is conserved, and the profile a stop leaves
    behind has the same cumulative solid content C(z) as the field the run samples."""
    edges = np.concatenate([[0.0], np.sort(cuts) * H, [H]])
    prof = Profile(edges, np.array(pors[: edges.size - 1]))
    water = None if water_frac is None else water_frac * H
    traj = trajectory(prof, z_start_frac * H, phi_c, U, water)
    end = traj.tau_compaction_end
    tau = tau_frac * (end if math.isfinite(end) else traj.tau_full)
    later = traj.profile_at(tau)
    assert later.total_solid == pytest.approx(prof.total_solid, rel=1e-12)
    z = np.linspace(0.0, H * 1.05, 301)
    c_field = traj.cumulative(z[None, :], np.array([tau]))[0]
    assert np.allclose(c_field, later.cumulative(z), rtol=0, atol=1e-12)
    assert later.surface == pytest.approx(traj.surface(np.array([tau]))[0], rel=1e-12)
    assert np.all(np.diff(later.edges) > 0)
    # nothing ends up looser than it was, nothing denser than phi_c unless it already was
    assert later.porosity.min() >= min(phi_c, prof.porosity.min()) - 1e-15
