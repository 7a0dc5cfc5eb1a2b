# BopBop in a container. Two build stages on debian:bookworm build the front end's page (its npm
# packages and esbuild from the lockfile, then web/tools/build.mjs) and compile the release
# binary; the runtime stage on bookworm-slim holds only the binary, the built page (no
# node_modules), models/ and the libraries the binary links. See docs/deploy.md.
#   docker build -t bopbop . && docker run -p 8080:8080 -v bopbop-data:/data bopbop
# The target `worker` is a Dask worker with the Python package bopbop instead (docs/distributed.md):
#   docker build --target worker -t bopbop-worker . && docker run --network host bopbop-worker tcp://HOST:8786
# (apt-get clean in every stage: the base made by debootstrap, unlike Docker Hub's, keeps apt's
# caches.)

FROM debian:bookworm AS npm
# Extra root CAs, such as a TLS-intercepting proxy's (docker/ca-certificates/README.md), join the
# system bundle that npm is given.
COPY docker/ca-certificates/ /usr/local/share/ca-certificates/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nodejs npm ca-certificates \
 && update-ca-certificates \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/npm/web
COPY web/package.json web/package-lock.json ./
# With the dev dependencies: esbuild builds the page here, and only the page leaves this stage.
RUN npm ci --no-audit --no-fund --loglevel=error --cafile /etc/ssl/certs/ca-certificates.crt
COPY web ./
RUN node tools/build.mjs /opt/npm/built

FROM debian:bookworm AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      g++ cmake ninja-build ccache libeigen3-dev liburdfdom-dev nlohmann-json3-dev libboost-dev \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
# Built in /opt/bopbop, so the binary's default --web and --models (its source folder's web/ and
# models/) are where the runtime stage puts them. The context is only what the build needs
# (.dockerignore), so one COPY takes it all.
WORKDIR /opt/bopbop
COPY . .
# Release (-O3) without the tests and benchmarks, whose libraries the image does not need, and
# without the page's build (the npm stage's): the binary's default --web is then /opt/bopbop/web.
# ccache's cache outlives the build, so a rebuild recompiles only the files that changed.
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DBOPBOP_BENCHMARKS=OFF \
      -DBOPBOP_PYTHON=OFF -DBOPBOP_WEB=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
 && cmake --build build --target bopbop \
 && strip build/server/bopbop

# The Python package bopbop for Debian's python3: the extension module and the pure-Python parts in
# build-python/python/bopbop, with their copy of the reference robot.
FROM build AS python-build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends pybind11-dev python3-dev \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S . -B build-python -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DBOPBOP_BENCHMARKS=OFF \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
 && cmake --build build-python --target _bopbop \
 && strip build-python/python/bopbop/_bopbop.*.so

# A Dask worker that solves BopBop's gaits (docs/distributed.md): Debian's python3-distributed and
# numpy, the package in Debian's python3 path, and `dask worker` as the command; the arguments are
# the scheduler's address and dask worker's flags.
FROM debian:bookworm-slim AS worker
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends python3-distributed python3-numpy \
      liburdfdom-model3.0 \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && groupadd --gid 10001 bopbop \
 && useradd --uid 10001 --gid bopbop --home-dir /tmp --no-create-home --shell /usr/sbin/nologin bopbop
COPY --from=python-build /opt/bopbop/build-python/python/bopbop /usr/local/lib/python3.11/dist-packages/bopbop
USER 10001:10001
WORKDIR /tmp
ENTRYPOINT ["dask", "worker"]

FROM debian:bookworm-slim
# liburdfdom-model3.0 brings the binary's other two libraries, console-bridge and tinyxml.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends liburdfdom-model3.0 \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && groupadd --gid 10001 bopbop \
 && useradd --uid 10001 --gid bopbop --home-dir /data --no-create-home --shell /usr/sbin/nologin bopbop \
 && mkdir /data && chown bopbop:bopbop /data
# Least often changed first, so a rebuild after a code change copies only the binary.
COPY models /opt/bopbop/models
COPY --from=npm /opt/npm/built /opt/bopbop/web
COPY --from=build /opt/bopbop/build/server/bopbop /usr/local/bin/bopbop
# Numeric, so a runtime can tell it is not root without reading /etc/passwd (runAsNonRoot).
USER 10001:10001
EXPOSE 8080
# The presets. A new named volume takes this folder's owner, so the server can write to it.
VOLUME /data
# bash's /dev/tcp rather than curl, whose libraries would add 12 MB to the image.
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s \
  CMD bash -c 'exec 3<>/dev/tcp/127.0.0.1/8080 && printf "GET /api/health HTTP/1.0\r\n\r\n" >&3 && head -n 1 <&3 | grep -q " 200 "'
# Arguments to `docker run IMAGE ...` are appended, and a later flag wins over an earlier one.
ENTRYPOINT ["/usr/local/bin/bopbop", "serve", "--host", "0.0.0.0", "--port", "8080", "--data", "/data"]
