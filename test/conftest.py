import os
import random
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

# Keep DDS traffic on this machine and away from other ROS graphs running here.
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(random.randint(1, 100)))
sys.path.insert(0, str(Path(__file__).parent))

from ro_slm_ros.config import DEFAULTS, model_choice  # noqa: E402


@pytest.fixture
def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture(scope="session")
def chat_server():
    """A real OpenAI-compatible server (llama_cpp.server with the shipped base model) on loopback."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    process = subprocess.Popen(
        [sys.executable, "-m", "llama_cpp.server", "--model", str(model_choice(DEFAULTS).path),
         "--host", "127.0.0.1", "--port", str(port), "--n_threads", "2", "--n_ctx", "2048"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base_url = f"http://127.0.0.1:{port}/v1"
    deadline = time.monotonic() + 60
    while True:
        try:
            urllib.request.urlopen(f"{base_url}/models", timeout=1).read()
            break
        except OSError:
            if time.monotonic() > deadline or process.poll() is not None:
                process.kill()
                pytest.fail("llama_cpp.server did not start")
            time.sleep(0.2)
    yield base_url
    process.terminate()
    process.wait(timeout=10)
