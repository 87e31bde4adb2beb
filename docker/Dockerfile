# Reproducible dtmpc on Debian 12. The image installs dependencies with the same
# script as the README and CI (scripts/install-deps.sh), so they cannot drift, and
# builds with the CI preset (Release, warnings as errors) into build/ci, so the
# test command `bash scripts/test.sh` inside the image reuses that build.
#   docker build -f docker/Dockerfile -t dtmpc .
#   docker run --rm -p 8080:8080 dtmpc      # the dashboard on http://localhost:8080/
#   docker run --rm dtmpc dtmpc run         # headless closed-loop run (the main job)
#   docker run --rm dtmpc bash scripts/test.sh
FROM debian:bookworm
WORKDIR /dtmpc
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset ci && cmake --build --preset ci -j "$(nproc)" \
 && ln -s /dtmpc/build/ci/src/dtmpc /usr/local/bin/dtmpc
EXPOSE 8080
ENTRYPOINT []
# Inside the container the dashboard listens on all interfaces; `-p 8080:8080`
# publishes it (bind the host side to 127.0.0.1 unless others may use it).
CMD ["dtmpc", "serve", "--bind", "0.0.0.0", "--port", "8080"]
