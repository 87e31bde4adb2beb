# dtmpc's planner, simulator and dashboard as three services of the one image (docs/ros2.md,
# "Docker"). From the repository root:
#   docker compose -f docker/compose.yaml up --build            # node + sim + dashboard
#   docker compose -f docker/compose.yaml --profile ros2 up     # and a ROS 2 container echoing
#                                                               # /dtmpc/plan
#   docker compose -f docker/compose.yaml restart node          # the sim falls back and resumes
# The services find each other over DDS on the compose network (docker/cyclonedds-compose.xml);
# ROS_DOMAIN_ID (default 0) selects the domain for all of them; ROS_DISTRO (default jazzy) the
# ROS 2 graph layout node and sim publish (set ROS_DISTRO=humble with a Humble ROS2_IMAGE). The
# sim's log lands in docker/out/sim.json.
x-dtmpc: &dtmpc
  image: dtmpc
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-0}"
    ROS_DISTRO: "${ROS_DISTRO:-jazzy}"
    CYCLONEDDS_URI: "file:///dtmpc/docker/cyclonedds-compose.xml"
  networks: [dds]
  init: true  # SIGTERM reaches dtmpc: `docker compose stop` ends node and sim cleanly

services:
  node:
    <<: *dtmpc
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["dtmpc", "node", "${DTMPC_SCENARIO:-phantom_cleared}"]
    restart: unless-stopped

  sim:
    <<: *dtmpc
    # Either process may start first: the sim waits up to --wait-for-node for a node.
    command: ["dtmpc", "sim", "--dds", "${DTMPC_SCENARIO:-phantom_cleared}",
              "--realtime-factor", "1", "--wait-for-node", "300", "--out", "/out/sim.json"]
    volumes: ["./out:/out"]

  dashboard:
    <<: *dtmpc
    # The browser dashboard showing what the node publishes (http://127.0.0.1:8080 on the host);
    # SCENARIO must be the node's (it gives the plan layout and the world drawn).
    command: ["dtmpc", "serve", "--dds", "${DTMPC_SCENARIO:-phantom_cleared}", "--bind", "0.0.0.0"]
    ports: ["127.0.0.1:8080:8080"]

  ros2:
    # For users who have ROS 2 (Jazzy here; Humble works the same): builds dtmpc_msgs from this
    # repository in a colcon workspace, then echoes the plan with rmw_cyclonedds_cpp.
    profiles: [ros2]
    image: "${ROS2_IMAGE:-ros:jazzy-ros-base}"
    environment:
      ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-0}"
      RMW_IMPLEMENTATION: rmw_cyclonedds_cpp
    volumes:
      - ../src/dds/dtmpc_msgs:/ws/src/dtmpc_msgs:ro
      - ./ros2/echo_plan.sh:/echo_plan.sh:ro
    command: ["bash", "/echo_plan.sh"]
    networks: [dds]

networks:
  dds: {}
