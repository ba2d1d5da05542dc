# graspd: multi-stage image. The build stage installs exactly the package list CI uses
# (scripts/debian-packages.txt via scripts/install-deps.sh) and builds with the same CMake
# preset; the runtime stage carries only the runtime libraries (docker/runtime-packages.txt),
# the binaries and the plugins, and runs as a non-root user.
#
#   docker build -f docker/Dockerfile -t graspd .
#   docker run --rm -p 50051:50051 -v $PWD/token:/run/secrets/graspd_token:ro graspd
# /results belongs to the graspd user, so a fresh volume mounted there (compose, a campaign run
# with `--entrypoint /opt/graspd/bin/graspctl`) is writable without root.

FROM debian:12 AS build
WORKDIR /src
COPY scripts/debian-packages.txt scripts/install-deps.sh scripts/
RUN bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DGRASPD_BUILD_TESTS=OFF -DGRASPD_BUILD_BENCH=OFF \
 && cmake --build --preset release --target graspd graspctl \
 && cmake --install build/release --prefix /opt/graspd --component runtime

FROM debian:12-slim AS runtime
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && sed -e 's/#.*//' -e '/^[[:space:]]*$/d' /tmp/runtime-packages.txt \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin graspd \
 && install -d -o 10001 -g 10001 /results
COPY --from=build /opt/graspd /opt/graspd
COPY docker/graspd.yaml /etc/graspd/graspd.yaml
USER 10001:10001
# gRPC, and Prometheus GET /metrics (docker/graspd.yaml)
EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD ["/opt/graspd/bin/graspctl", "health", "--server", "127.0.0.1:50051", \
       "--token-file", "/run/secrets/graspd_token"]
ENTRYPOINT ["/opt/graspd/bin/graspd"]
CMD ["--config", "/etc/graspd/graspd.yaml"]
