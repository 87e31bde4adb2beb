# Reproducible dtmpc on Debian 12, in two stages.
#
# build (the CI image): installs the build and test dependencies with the same script as the
# README and CI (scripts/install-deps.sh), so they cannot drift, and builds with the CI preset
# (Release, warnings as errors) into build/ci, so the test command `bash scripts/test.sh` inside
# the image reuses that build.
#   docker build -f docker/Dockerfile --target build -t dtmpc:build .
#   docker run --rm dtmpc:build bash scripts/test.sh
#
# runtime (the default target, for a run or the dashboard): the `dtmpc` program, the built page
# (web/dist), scenarios/ and the Cyclone DDS configuration of docker/compose.yaml on a plain
# Debian 12 with only the shared libraries the program loads (scripts/install-deps.sh --runtime).
#   docker build -f docker/Dockerfile -t dtmpc .
#   docker run --rm -p 8080:8080 dtmpc      # the dashboard on http://localhost:8080/
#   docker run --rm dtmpc dtmpc run         # headless closed-loop run (the main job)
FROM debian:bookworm AS build
WORKDIR /dtmpc
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset ci && cmake --build --preset ci -j "$(nproc)" \
 && ln -s /dtmpc/build/ci/src/dtmpc /usr/local/bin/dtmpc
EXPOSE 8080
ENTRYPOINT []
CMD ["dtmpc", "serve", "--bind", "0.0.0.0", "--port", "8080"]

FROM debian:bookworm AS runtime
WORKDIR /dtmpc
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/*
# The paths the program was built with: scenarios/ and web/dist/ of the source tree, /dtmpc.
COPY --from=build /dtmpc/build/ci/src/dtmpc /usr/local/bin/dtmpc
COPY --from=build /dtmpc/web/dist web/dist
COPY --from=build /dtmpc/scenarios scenarios
COPY --from=build /dtmpc/docker/cyclonedds-compose.xml docker/cyclonedds-compose.xml
# Fails the image build when a shared library of the program is missing.
RUN if ldd /usr/local/bin/dtmpc | grep 'not found'; then exit 1; fi && dtmpc version
EXPOSE 8080
ENTRYPOINT []
# Inside the container the dashboard listens on all interfaces; `-p 8080:8080`
# publishes it (bind the host side to 127.0.0.1 unless others may use it).
CMD ["dtmpc", "serve", "--bind", "0.0.0.0", "--port", "8080"]
