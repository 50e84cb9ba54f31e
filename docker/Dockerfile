# syntax=docker/dockerfile:1
#
# roadside-tracker container image (issue 6, item 4). Build from the repository
# root, for either architecture (see the README, "Container"):
#
#   docker buildx build -f docker/Dockerfile --platform linux/arm64 -t roadside-tracker:arm64 --load .
#
# Stages:
#   build    Debian 12 with every build dependency (tools/install-deps.sh, the
#            same script CI runs), the release build, and the .deb made by
#            tools/packaging/build-deb.sh (the same script the package test runs).
#   deb      only the .deb: --target deb --output type=local,dest=out/
#   runtime  Debian 12 slim plus that .deb, whose Depends (from dpkg-shlibdeps)
#            pull exactly the runtime libraries: no compiler, no -dev package.
#   cross    the arm64 .deb cross-built on the build machine's own platform
#            (tools/arm64/run.sh: Debian's cross toolchain and an arm64
#            sysroot of Debian 12 packages, the package checked by
#            tools/arm64/check-deb.sh), no emulated compiler:
#              docker buildx build -f docker/Dockerfile --target crossdeb --output type=local,dest=out/ .
#            The runtime stage for linux/arm64 installs either .deb: the same
#            CPack rules, Depends from the same runtime library packages.
#   crossdeb only that .deb.
ARG DEBIAN_IMAGE=debian:12
ARG RUNTIME_IMAGE=debian:12-slim

FROM ${DEBIAN_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# The dependency layer is cached until the script changes.
COPY tools/install-deps.sh tools/install-deps.sh
RUN tools/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# Tests are CI's job (tools/test.sh); the image builds what it ships.
RUN cmake --preset release -DRT_BUILD_TESTS=OFF \
 && cmake --build --preset release \
 && tools/packaging/build-deb.sh build/release /out

FROM scratch AS deb
COPY --from=build /out/*.deb /

FROM --platform=$BUILDPLATFORM ${DEBIAN_IMAGE} AS cross
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
COPY tools/install-deps.sh tools/install-deps.sh
RUN tools/install-deps.sh
COPY . .
RUN RT_ARM64_STEPS="deps sysroot build package" tools/arm64/run.sh \
 && mkdir -p /out && cp build/arm64/package/roadside-tracker_*_arm64.deb /out/

FROM scratch AS crossdeb
COPY --from=cross /out/*.deb /

FROM ${RUNTIME_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/*.deb /tmp/
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/roadside-tracker_*.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/*.deb \
 && useradd --system --no-create-home --home-dir /var/lib/roadside-tracker --shell /usr/sbin/nologin roadside \
 && install -d -o roadside -g roadside -m 0750 /var/lib/roadside-tracker /var/log/roadside-tracker
# The checked default config: replace it by mounting /etc/roadside-tracker.
RUN /usr/bin/roadside-tracker --config /etc/roadside-tracker/roadside-tracker.yaml --check-config
USER roadside
WORKDIR /var/lib/roadside-tracker
# SIGTERM -> STOPPING, stages drained, exit 0 (compose: stop_grace_period).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/roadside-tracker"]
CMD ["--config", "/etc/roadside-tracker/roadside-tracker.yaml"]
