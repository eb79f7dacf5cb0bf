"""The MAVLink backend against a real ArduCopter SITL (``../shared/sitl``), in a private network namespace.

``scripts/bench_sitl.py`` starts SITL and flies the whole scenario through ``MissionRunner``
(re-running itself under ``unshare -n``); this test checks what it reports. At ``--speedup 5``
it takes about two minutes, three SITL boots included.
"""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SITL = ROOT.parent / "shared" / "sitl"
SPEEDUP = 5


def _skip_reason() -> str | None:
    if not (SITL / "arducopter").exists():
        return f"no ArduCopter SITL binary at {SITL / 'arducopter'}"
    try:
        subprocess.run(["unshare", "-n", "true"], check=True, capture_output=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "cannot create a private network namespace (unshare -n needs root or user namespaces)"
    return None


@pytest.fixture(scope="module")
def flown() -> dict:
    if (reason := _skip_reason()) is not None:
        pytest.skip(reason)
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "bench_sitl.py"), "--speedup", str(SPEEDUP),
                          "--sitl", str(SITL)], capture_output=True, text=True, timeout=540)
    assert run.stdout.strip(), run.stderr[-3000:]
    results = json.loads(run.stdout)
    assert run.returncode == 0, f"{results}\n{run.stderr[-3000:]}"
    return results


def test_ready_after_boot_and_geofence_rejection_sends_nothing(flown):
    assert flown["boot_to_ready_s"] < 60
    assert "geofence" in flown["geofence"]
    assert flown["geofence_commands_seen"] == 0


def test_square_and_turns_return_settled_on_target(flown):
    assert flown["square"]["state"] == "done", flown["square"]["detail"]
    ends = [end for end in flown["skill_ends"] if end["skill"] in ("takeoff", "fly_to", "set_yaw")]
    assert len([end for end in ends if end["skill"] == "fly_to"]) >= 5
    for end in ends:
        assert end["speed_m_s"] < 0.1 and abs(end["yaw_rate_deg_s"]) < 2.0, end
        assert end.get("distance_m", 0.0) < 0.3 and end.get("yaw_error_deg", 0.0) < 3.0, end


def test_land_from_10_m(flown):
    assert flown["land"]["state"] == "done", flown["land"]["detail"]
    assert flown["land"]["actions"][0][2] == pytest.approx(10, abs=0.5)


def test_abort_mid_leg_holds(flown):
    abort = flown["abort"]
    assert abort["state"] == "aborted" and abort["detail"].endswith("vehicle holding")
    assert abort["abort_to_outcome_s"] < 0.5
    assert abort["speed_3s_later_m_s"] < 0.2


def test_sitl_kill_fails_the_program_and_the_restarted_autopilot_flies(flown):
    loss = flown["link_loss"]
    assert loss["state"] == "failed" and "link lost" in loss["detail"]
    assert "holding" not in loss["detail"]
    assert loss["readiness_after"] is not None
    assert loss["kill_to_failed_s"] < 3.0
    assert flown["restart_to_ready_s"] < 60
    assert flown["after_restart"]["state"] == "done", flown["after_restart"]["detail"]


def test_roslm_node_flies_sitl_reports_the_loss_and_flies_again_after_the_restart(flown):
    node = flown["node"]
    assert node["ready_at_start"]
    assert node["geofence"]["state"] == "rejected" and "geofence" in node["geofence"]["detail"]
    assert node["geofence"]["commands_seen"] == 0
    assert node["flight"]["state"] == "done", node["flight"]["detail"]
    assert len(node["flight"]["actions"]) == 3
    assert node["kill_to_waiting_s"] < 5.0 and "link lost" in node["waiting_detail"]
    assert node["while_down"]["state"] == "rejected" and "vehicle not ready" in node["while_down"]["detail"]
    assert node["after_restart"]["state"] == "done", node["after_restart"]["detail"]
