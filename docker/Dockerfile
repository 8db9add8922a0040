# AutoMoMa planning service image (Debian 12). Build from the repo root:
#   docker build -f docker/Dockerfile -t automoma .
#   docker run -p 50051:50051 -p 9464:9464 automoma
FROM debian:12 AS build
WORKDIR /src
COPY scripts/install_deps.sh scripts/
RUN scripts/install_deps.sh
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAUTOMOMA_BUILD_TESTS=OFF -DAUTOMOMA_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" --target automoma-server automoma

FROM debian:12
RUN apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libyaml-cpp0.7 libprometheus-cpp-pull1.0 liburdfdom-model3.0 \
      libfcl0.7 liboctomap1.9 libassimp5 libhdf5-103-1 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/automoma-server /src/build/bin/automoma /usr/local/bin/
COPY configs /opt/automoma/configs
EXPOSE 50051 9464
# 0.0.0.0 inside the container is how the published port reaches the server;
# plaintext there needs --allow-insecure-remote. For TLS, mount certificates
# and add --tls-cert/--tls-key (and --tokens-file) instead.
ENTRYPOINT ["automoma-server", "--config", "/opt/automoma/configs/server.yaml", "--listen", "0.0.0.0:50051", "--metrics", "0.0.0.0:9464", "--allow-insecure-remote"]
