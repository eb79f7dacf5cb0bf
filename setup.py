from glob import glob

from setuptools import find_packages, setup

package_name = "ro_slm_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"share/{package_name}/config", glob("config/*.yaml")),
        (f"share/{package_name}/suites", glob("suites/*")),
        (f"share/{package_name}/models", glob("models/*.yaml") + glob("models/*.gguf") + glob("models/*.md")),
    ],
    python_requires=">=3.10",
    install_requires=[
        "numpy",
        "pyyaml",
        "pymavlink",
        "llama-cpp-python==0.3.36",
        "tqdm",
        "matplotlib",
    ],
    extras_require={
        # llama_cpp.server: the local OpenAI-compatible endpoint that the tests talk to.
        "test": ["pytest", "fastapi", "uvicorn", "sse-starlette", "starlette-context", "pydantic-settings"],
        "train": ["torch==2.13.0", "transformers==5.27.0", "peft==0.22.0", "gguf", "sentencepiece", "safetensors"],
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
            "roslm = ro_slm_ros.cli:main",
        ],
    },
)
