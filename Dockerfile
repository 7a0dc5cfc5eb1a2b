# BopBop in a container: a build stage on debian:bookworm, a runtime stage on bookworm-slim with
# only the binary, the front end (with its npm packages), the models and the runtime libraries.
#   docker build -t bopbop . && docker run -p 8080:8080 -v bopbop-data:/data bopbop
FROM debian:bookworm AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      g++ cmake ninja-build pkg-config libeigen3-dev liburdfdom-dev nlohmann-json3-dev libboost-dev \
      nodejs npm ca-certificates \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt CMakePresets.json ./
COPY engine engine
COPY server server
COPY bench bench
COPY models models
COPY web web
# Release (-O3) without the tests and benchmarks, whose libraries the image does not need.
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DBOPBOP_BENCHMARKS=OFF \
 && cmake --build build --target bopbop \
 && strip build/server/bopbop
RUN cd web && npm ci --omit=dev --no-audit --no-fund --loglevel=error

FROM debian:bookworm-slim
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      liburdfdom-model3.0 libconsole-bridge1.0 libtinyxml2.6.2v5 curl \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin bopbop \
 && mkdir -p /data && chown bopbop:bopbop /data
COPY --from=build /src/build/server/bopbop /usr/local/bin/bopbop
COPY --from=build /src/web /opt/bopbop/web
COPY --from=build /src/models /opt/bopbop/models
USER bopbop
WORKDIR /data
EXPOSE 8080
VOLUME /data
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s \
  CMD curl -fsS http://127.0.0.1:8080/api/health || exit 1
ENTRYPOINT ["/usr/local/bin/bopbop", "serve", "--web", "/opt/bopbop/web", "--models", "/opt/bopbop/models", "--data", "/data"]
CMD ["--host", "0.0.0.0", "--port", "8080"]
