from setuptools import find_packages, setup

setup(
    name="legged_gym_sata",
    version="0.1.0",
    description="SATA torque-based legged locomotion (Unitree Go2) on batched MuJoCo, trained with rsl-rl",
    packages=find_packages(include=["legged_gym", "legged_gym.*"]),
    python_requires=">=3.10",
    install_requires=[
        "torch>=2.5,<=2.13.0",  # 2.13.0 is the local CPU build; an open range pulls a multi-GB CUDA build
        "mujoco[sysid]==4.0.1",  # mujoco.sysid: identify_go2.py's fit (scipy, plotly, tabulate, colorama)
        "rsl-rl-lib==5.5.1",
        "numpy",
        "tensorboard",
        "pyyaml",
        "tensordict",
        "onnx",  # policy export (and its reference evaluator in the tests)
        "onnxscript",  # torch.onnx's exporter
        "imageio",  # play.py --video
        "imageio-ffmpeg",  # its MP4 encoder, a bundled ffmpeg binary
        "matplotlib",  # play.py --plot
        "tqdm",  # progress bars on the long commands (evaluate, robustness, ablation, fit_estimator, videos)
        "mcap",  # robot-side run logs (deploy_go2 writes them; plot_run, replay_run and Foxglove Studio read them)
    ],
    extras_require={
        "test": ["pytest"],
        # deploy_go2.py / go2_dds_sim.py: CycloneDDS's Python binding as a wheel with its C library inside;
        # unitree-sdk2 itself goes in with --no-deps (README, "Deploy on a Go2"): it pins cyclonedds 0.10.2,
        # a source package that needs a CycloneDDS C installation
        "robot": ["cyclonedds==11.0.1"],
    },
)
