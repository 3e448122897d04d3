"""Running an exported policy outside the training env, from its folder alone (deploy.json, policy.pt,
scene.xml): the observation and actuator a robot computes (`observation`, `actuators`, `controller`), and the
Unitree Go2 over unitree_sdk2 with its safety layer (`unitree`, `safety`, `dds_sim`)."""
