# Reproducible dtmpc runs on Debian 12. The image installs dependencies with the
# same script as the README and CI (scripts/install-deps.sh), so they cannot drift.
#   docker build -f docker/Dockerfile -t dtmpc .
#   docker run --rm dtmpc                   # closed-loop run of the default scenario
#   docker run --rm dtmpc bash scripts/test.sh
FROM debian:bookworm
WORKDIR /dtmpc
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release && cmake --build --preset release -j "$(nproc)"
ENTRYPOINT []
CMD ["./build/release/src/dtmpc", "run"]
