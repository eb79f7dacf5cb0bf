"""The shipped params file, loaded the way ros2 run would load it, declares every parameter."""
from pathlib import Path

import pytest
import rclpy

from ro_slm_ros import config
from ro_slm_ros.node import RoslmNode

PARAMS_FILE = Path(__file__).resolve().parent.parent / "config" / "roslm.yaml"


def make_node(tmp_path, *extra_args):
    context = rclpy.context.Context()
    rclpy.init(context=context)
    try:
        return context, RoslmNode(context=context, cli_args=["--ros-args", "--params-file", str(PARAMS_FILE),
                                                            "-p", f"audit_log:={tmp_path / 'a.jsonl'}", *extra_args])
    except Exception:
        rclpy.shutdown(context=context)
        raise


def test_shipped_file_is_the_rendered_parameter_table():
    assert PARAMS_FILE.read_text() == config.render_params_yaml()


def test_node_declares_every_parameter_from_the_params_file(tmp_path):
    context, node = make_node(tmp_path)
    try:
        for spec in config.PARAMETERS:
            parameter = node.get_parameter(spec.name)
            expected = str(tmp_path / "a.jsonl") if spec.name == "audit_log" else spec.default
            assert parameter.value == expected, spec.name
            assert node.describe_parameter(spec.name).description == spec.description
        assert node.get_parameter("vehicle.backend").value == "sim"
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_unknown_parameter_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="unknown parameters: safety.max_altitude"):
        make_node(tmp_path, "-p", "safety.max_altitude:=5.0")


def test_bad_choice_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="vehicle.backend must be one of"):
        make_node(tmp_path, "-p", "vehicle.backend:=airsim")


def test_cli_reads_the_same_file():
    params = config.load_params(PARAMS_FILE)
    assert params == config.DEFAULTS
    with pytest.raises(ValueError, match="unknown parameter"):
        config.load_params(PARAMS_FILE, {"safety.max_alt": 3})
