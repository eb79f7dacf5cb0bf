import re
from collections import defaultdict
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

package_name = "ro_slm_ros"


def shipped_model_files() -> list[tuple[str, list[str]]]:
    """models/default.yaml, the model card, and the files default.yaml names inside this package.

    The keys are read with a regex, not yaml, so that building needs nothing beyond setuptools.
    A ``pip:`` path or ``null`` names nothing to install; a named file that is missing is an error.
    """
    named = re.findall(r"""^[ \t]*(?:base|lora):[ \t]*["']?([^"'#\s]+)""",
                       Path("models/default.yaml").read_text(), flags=re.MULTILINE)
    files = ["models/default.yaml", "models/README.md"]
    files += [path for path in named if not path.startswith("pip:") and path not in ("null", "~")]
    missing = [path for path in files if not Path(path).is_file()]
    if missing:
        raise SystemExit(f"models/default.yaml names missing files: {', '.join(missing)}")
    by_folder = defaultdict(list)
    for path in files:
        by_folder[f"share/{package_name}/{Path(path).parent.as_posix()}"].append(path)
    return sorted(by_folder.items())


setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"share/{package_name}/config", glob("config/*.yaml")),
        (f"share/{package_name}/suites", glob("suites/*")),
        *shipped_model_files(),
    ],
    python_requires=">=3.10",
    install_requires=[
        "numpy",
        "pyyaml",
        "pymavlink",
        "llama-cpp-python==0.3.36",
        "gguf",  # the install-time merge of the adapter into the base (ro_slm_ros/merge.py)
        "tqdm",
        "matplotlib",
    ],
    extras_require={
        # llama_cpp.server: the local OpenAI-compatible endpoint that the tests talk to.
        "test": ["pytest", "hypothesis", "fastapi", "uvicorn", "sse-starlette", "starlette-context", "pydantic-settings"],
        # trl: SFTTrainer and GRPOTrainer (it brings datasets and accelerate); accelerate launch runs them on GPUs.
        "train": ["torch==2.13.0", "transformers==5.27.0", "peft==0.22.0", "trl==1.20.0", "accelerate", "datasets",
                  "sentencepiece", "safetensors"],
    },
    zip_safe=True,
    maintainer="ro_slm_ros maintainers",
    maintainer_email="maintainers@ro-slm-ros.invalid",
    description="Onboard small language models that turn instructions into verified robot programs and fly them.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "roslm_node = ro_slm_ros.node:main",
            "roslm_sim_vehicle = ro_slm_ros.sim_vehicle_node:main",
            "roslm_sim_rover = ro_slm_ros.sim_rover_node:main",
            "roslm = ro_slm_ros.cli:main",
        ],
    },
)
