"""The rover profile: its contract, executor whitelist and pre-flight, and roslm_node driving
roslm_sim_rover over real cmd_vel/odom topics."""
import inspect
import json
import math
import time
from pathlib import Path

import pytest
import rclpy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Empty, String

from ro_slm_ros import config, executor, prompt, rover_contract
from ro_slm_ros.composition import LocalGraph
from ro_slm_ros.errors import SkillError
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.model import Generation
from ro_slm_ros.preflight import PlanRejected, check_plan, dry_run
from ro_slm_ros.profiles import ROVER
from ro_slm_ros.safety import RoverSafetyGuard, RoverSafetyLimits
from ro_slm_ros.sim_rover_node import SimRoverNode
from ro_slm_ros.vehicles import Rover
from ro_slm_ros.vehicles.kinematic import ROVER_START, SimulatedRover
from ro_slm_ros.vehicles.ros_rover import RosRover

PROFILES_DOC = Path(__file__).resolve().parent.parent / "docs" / "profiles.md"
ROVER_PARAMS = {"robot.profile": "rover", "vehicle.backend": "cmd_vel", "audit_log": ""}
L_SHAPE = "gv.move(1.5, 0)\ngv.turn(90)\ngv.move(1, 0)"
# The last move is shorter than the position tolerance: it must still be driven.
DRIVE = L_SHAPE + "\ngv.move(0, 0.2)"


def plan_of(source, start=ROVER_START):
    return dry_run(source, start, profile=ROVER)


# contract, executor, pre-flight
@pytest.mark.parametrize("backend", [SimulatedRover, RosRover])
def test_every_rover_backend_implements_every_skill_with_the_contract_arity(backend):
    for skill in rover_contract.SKILLS.values():
        method = getattr(backend, skill.name)
        assert len(inspect.signature(method).parameters) - 1 == len(skill.params), skill.name
    assert not inspect.isabstract(backend) and issubclass(backend, Rover)


def test_the_executor_accepts_rover_programs_and_refuses_drone_and_unknown_calls():
    for name, skill in rover_contract.SKILLS.items():
        executor.parse_program(f"x = gv.{name}({', '.join('1' for _ in skill.params)})", api=ROVER.api)
    for program, reason in [("aw.takeoff()", "only gv.*"), ("x = aw.get_yaw()", "only gv.*"),
                            ("gv.fly_to([1, 0, 0])", "gv.fly_to is not a skill"),
                            ("gv.move(1)", "takes 2 argument"), ("gv = 3", "cannot assign to 'gv'")]:
        with pytest.raises(executor.ProgramRejected, match=reason):
            executor.parse_program(program, api=ROVER.api)
    with pytest.raises(executor.ProgramRejected, match="only aw.*"):
        executor.parse_program("gv.move(1, 0)")


def test_the_profiles_doc_has_the_rover_contract_table():
    assert rover_contract.api_reference_markdown() in PROFILES_DOC.read_text()


@pytest.mark.parametrize("yaw, forward_left, offset", [
    (0, (1, 0), (1, 0)), (0, (0, 1), (0, 1)), (90, (1, 0), (0, 1)), (90, (0, 1), (-1, 0)), (180, (0, -1), (0, 1)),
])
def test_body_frame_is_x_forward_y_left_with_yaw_counter_clockwise(yaw, forward_left, offset):
    assert rover_contract.body_to_odom(*forward_left, yaw) == pytest.approx(offset, abs=1e-9)


def test_a_rehearsed_rover_program_ends_where_the_contract_says():
    plan = plan_of("x, y, yaw = gv.get_pose()\n" + L_SHAPE + "\ngv.turn(-135)\ngv.move_to(x, y)\ngv.stop()")
    assert plan.actions == [[1.5, 0, 0, 0], [0, 0, 0, 90], [0, 1, 0, 0], [0, 0, 0, -135], [-1.5, -1, 0, 0]]
    assert plan.calls[-1].after == pytest.approx((0, 0, 0, 315))
    assert plan.duration_s == pytest.approx(3 + 1.5 + 2 + 2.25 + math.hypot(1.5, 1) / 0.5)
    check_plan(plan, RoverSafetyLimits())


def test_the_rover_prompt_lists_every_skill_and_its_examples_do_what_they_say():
    system = prompt.rover_gsce_system_prompt()
    assert all(skill.signature in system for skill in rover_contract.SKILLS.values())
    (_, square), (_, out_and_back) = prompt.ROVER_WORKED_EXAMPLES
    assert plan_of(square).actions == [[1.5, 0, 0, 0], [0, 0, 0, 90], [0, 1.5, 0, 0], [0, 0, 0, 90],
                                       [-1.5, 0, 0, 0], [0, 0, 0, 90], [0, -1.5, 0, 0], [0, 0, 0, 90]]
    assert plan_of(out_and_back).actions == [[2, 0, 0, 0], [0, -1, 0, 0], [-2, 1, 0, 0], [0, 0, 0, 90]]
    assert prompt.chat_messages("go", "rover-compact", ROVER.prompts)[0]["content"] == prompt.rover_compact_system_prompt()


@pytest.mark.parametrize("program, limits, reason", [
    ("gv.move(11, 0)", RoverSafetyLimits(), "beyond the 10 m geofence"),
    ("gv.move_to(3, 4)\ngv.move_to(0, 0)", RoverSafetyLimits(geofence_radius_m=4.9), "beyond the 4.9 m geofence"),
    ("gv.move(1, 0)", RoverSafetyLimits(max_speed_m_s=0.3), "over the 0.3 m/s speed limit"),
    ("gv.turn(90)", RoverSafetyLimits(max_yaw_rate_deg_s=30), "over the 30 deg/s turn-rate limit"),
    ("x, y, yaw = gv.get_pose()\ngv.stop()", RoverSafetyLimits(), "does nothing"),
])
def test_preflight_rejects_a_rover_plan_that_breaks_a_limit(program, limits, reason):
    with pytest.raises(PlanRejected, match=reason):
        check_plan(plan_of(program), limits)


def test_the_runner_refuses_a_rover_program_leaving_the_geofence_and_nothing_moves():
    rover = SimulatedRover(ROVER_START)
    runner = MissionRunner(rover, profile=ROVER)
    with pytest.raises(Exception, match="beyond the 10 m geofence"):
        runner.preflight("for i in range(3):\n    gv.move(4, 0)")
    assert rover.trajectory == [(0.0, 0.0, 0.0, 0.0, 0.0)]
    with pytest.raises(ValueError, match="land"):
        MissionRunner(rover, on_abort="land", profile=ROVER)


def test_the_rover_guard_refuses_a_target_outside_the_geofence_on_its_own():
    guard = RoverSafetyGuard(SimulatedRover(ROVER_START), RoverSafetyLimits(geofence_radius_m=2))
    guard.move(1.5, 0)
    with pytest.raises(SkillError, match="safety guard refused gv.move_to"):
        guard.move_to(0, 3)
    assert guard.get_pose() == pytest.approx([1.5, 0, 0])


def test_the_rover_guard_sends_relative_motions_from_the_reading_the_plan_check_saw():
    class Swaying(SimulatedRover):
        """Reports a heading 10 degrees further round at every reading, and records what it is sent."""

        def __init__(self):
            super().__init__(ROVER_START)
            self.sent = []

        def state(self):
            self.model.yaw_deg = (self.model.yaw_deg + 10) % 360
            return super().state()

        def move_to(self, x, y):
            self.sent.append(("move_to", x, y))
            super().move_to(x, y)

        def turn_to(self, deg):
            self.sent.append(("turn_to", deg))
            super().turn_to(deg)

    rover = Swaying()
    guard = RoverSafetyGuard(rover, RoverSafetyLimits())
    seen = guard.state()  # what the recorder reads and the mission checks the call against
    guard.move(2, 0)
    yaw = math.radians(seen.yaw_deg)
    assert rover.sent == [("move_to", pytest.approx(2 * math.cos(yaw)), pytest.approx(2 * math.sin(yaw)))]
    seen = guard.state()
    guard.turn(30)
    assert rover.sent[1] == ("turn_to", pytest.approx((seen.yaw_deg + 30) % 360))


def test_the_rover_profile_needs_the_cmd_vel_backend():
    config.validate(dict(config.DEFAULTS, **ROVER_PARAMS))
    with pytest.raises(ValueError, match="needs vehicle.backend in"):
        config.validate(dict(config.DEFAULTS, **{"robot.profile": "rover"}))
    with pytest.raises(ValueError, match="needs vehicle.backend in"):
        config.validate(dict(config.DEFAULTS, **{"vehicle.backend": "cmd_vel"}))


# roslm_node and roslm_sim_rover over ROS
class FixedProgram:
    """A code model that answers every instruction with the same program."""

    def __init__(self, program: str):
        self.program = program

    def generate(self, instruction, temperature=None, seed=None, branch=None):
        return Generation(f"```python\n{self.program}\n```", 10, 5, 0.001, 0.002)

    def decisions(self, generation):
        return ()


class RoverGraph(LocalGraph):
    """LocalGraph under the rover profile, recording every Twist on /cmd_vel with its arrival time."""

    def __init__(self, model=None, **overrides):
        super().__init__(dict(ROVER_PARAMS, **overrides), model=model)
        self.twists: list[tuple[float, float, float, float]] = []
        self.client.create_subscription(Twist, "/cmd_vel", lambda m: self.twists.append(
            (time.monotonic(), m.linear.x, m.linear.y, m.angular.z)), 100)

    def pose(self):
        x, y, _, yaw = self.sim.state().pose
        return x, y, yaw


@pytest.fixture
def rover_graph():
    graphs = []

    def start(model=None, **overrides):
        graphs.append(RoverGraph(model, **overrides))
        return graphs[-1]

    yield start
    for graph in graphs:
        graph.close()


def moving(twist):
    return any(abs(v) > 1e-9 for v in twist[1:])


def first_zero_after(twists, since):
    """When the first zero Twist after ``since`` arrived."""
    return next(t[0] for t in twists if t[0] >= since and not moving(t))


def test_an_instruction_drives_roslm_sim_rover_to_where_the_plan_said(rover_graph):
    graph = rover_graph(FixedProgram(DRIVE))
    graph.instructions.publish(String(data=json.dumps(
        {"id": "r1", "text": "Drive 1.5 m forward, turn left 90 degrees, drive 1 m forward, then 20 cm left."})))
    final = graph.wait_terminal(1, 60.0)[0]
    assert graph.states_of("r1") == ["received", "generating", "executing", "done"], final
    planned = ([1.5, 0, 0, 0], [0, 0, 0, 90], [0, 1, 0, 0], [-0.2, 0, 0, 0])
    assert len(final["actions"]) == len(planned)
    for flown, action in zip(final["actions"], planned):
        assert flown[:3] == pytest.approx(action[:3], abs=0.1) and flown[3] == pytest.approx(action[3], abs=1.5)
    graph.spin_until(lambda: False, 0.3)
    x, y, yaw = graph.pose()
    assert (x, y) == pytest.approx((1.3, 1.0), abs=0.1) and yaw == pytest.approx(90, abs=1.5)
    assert graph.code == [DRIVE] and any(moving(t) for t in graph.twists) and not moving(graph.twists[-1])
    assert max(math.hypot(t[1], t[2]) for t in graph.twists) <= rover_contract.SPEED_M_S + 1e-6


def test_a_rejected_rover_program_sends_no_moving_twist(rover_graph):
    graph = rover_graph(FixedProgram("gv.move(20, 0)"))
    graph.instructions.publish(String(data="Drive 20 m forward."))
    graph.programs.publish(String(data="aw.takeoff()"))
    finals = {f["source"]: f for f in graph.wait_terminal(2, 20.0)}
    assert {f["state"] for f in finals.values()} == {"rejected"}
    assert "geofence" in finals["instruction"]["detail"] and "only gv.*" in finals["program"]["detail"]
    graph.spin_until(lambda: False, 0.5)
    assert not any(moving(t) for t in graph.twists)
    assert graph.pose() == pytest.approx((0, 0, 0), abs=1e-9) and graph.code == []


def test_abort_mid_move_publishes_a_zero_twist_and_the_rover_stops(rover_graph):
    graph = rover_graph()
    graph.programs.publish(String(data="gv.move(3, 0)"))
    assert graph.spin_until(lambda: graph.pose()[0] > 0.5, 10.0)
    aborted_at = time.monotonic()
    graph.aborts.publish(Empty())
    final = graph.wait_terminal(1, 10.0)[0]
    assert final["state"] == "aborted" and "stopped" in final["detail"], final
    assert first_zero_after(graph.twists, aborted_at) - aborted_at < 0.5
    assert not moving(graph.twists[-1])
    stopped_at = graph.pose()[0]
    graph.spin_until(lambda: False, 1.0)
    assert graph.pose()[0] == pytest.approx(stopped_at, abs=0.02) and stopped_at < 1.5


def test_lost_odometry_stops_the_rover_and_fails_the_program(rover_graph):
    graph = rover_graph(**{"vehicle.connect_timeout_s": 1.0})
    graph.programs.publish(String(data="gv.move(3, 0)"))
    assert graph.spin_until(lambda: graph.pose()[0] > 0.3, 10.0)
    graph.executor.remove_node(graph.sim)  # the simulator stops: no more odometry
    lost_at = time.monotonic()
    final = graph.wait_terminal(1, 10.0)[0]
    assert final["state"] == "failed" and "odometry lost" in final["detail"], final
    zero_at = first_zero_after(graph.twists, lost_at)
    assert zero_at - lost_at < 1.0  # the loss is noticed after 0.5 s without odometry
    assert not any(moving(t) for t in graph.twists if t[0] > zero_at)
    graph.executor.add_node(graph.sim)


def test_the_shipped_rover_model_drives_an_instruction_end_to_end(rover_graph):
    """The real GGUF rover model (models/default.yaml's rover entry, merged at first use) writes the
    program; the node checks it and drives roslm_sim_rover."""
    graph = rover_graph()
    graph.instructions.publish(String(data="Drive 1 m forward, then turn left 90 degrees."))
    finals = graph.wait_terminal(1, 240.0)  # the first instruction loads the model (merging it if uncached)
    assert finals, graph.statuses
    final = finals[0]
    assert final["state"] == "done", final
    assert graph.code and "gv." in graph.code[0] and "aw." not in graph.code[0]
    graph.spin_until(lambda: False, 0.3)
    x, y, yaw = graph.pose()
    assert (x, y) == pytest.approx((1.0, 0.0), abs=0.1) and yaw == pytest.approx(90, abs=1.5)


def test_the_sim_rover_publishes_odometry_at_20_hz_or_more():
    context = rclpy.context.Context()
    rclpy.init(context=context)
    try:
        sim = SimRoverNode(context=context)
        listener = rclpy.create_node("odom_listener", context=context)
        stamps = []
        listener.create_subscription(Odometry, "odom", lambda m: stamps.append(time.monotonic()),
                                     qos_profile_sensor_data)
        spinner = SingleThreadedExecutor(context=context)
        spinner.add_node(sim)
        spinner.add_node(listener)
        deadline = time.monotonic() + 3.0
        while time.monotonic() < deadline:
            spinner.spin_once(timeout_sec=0.01)
        assert len(stamps) > 10
        assert (len(stamps) - 1) / (stamps[-1] - stamps[0]) >= 20.0
        spinner.shutdown()
        listener.destroy_node()
        sim.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def test_the_rover_profile_loads_its_shipped_model_and_refuses_a_drone_prompt():
    params = config.load_params(None)
    params.update({"robot.profile": "rover", "vehicle.backend": "cmd_vel"})
    choice = config.model_choice(params)
    assert choice.lora_path.name == "ro-slm-smollm2-135m-rover.lora.gguf" and choice.lora_path.is_file()
    assert choice.prompt_style == "rover-compact"
    config.validate(params)
    params["model.prompt_style"] = "compact"
    with pytest.raises(ValueError, match="rover-compact"):
        config.validate(params)
    assert config.model_choice(config.load_params(None)).prompt_style == "moves"  # the drone's is unchanged
