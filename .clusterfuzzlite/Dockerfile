# ClusterFuzzLite build image (google.github.io/clusterfuzzlite/build-integration):
# OSS-Fuzz's base-builder (clang, libFuzzer, the sanitizers) with octoguard's
# build dependencies; the source is copied in, not cloned.
FROM gcr.io/oss-fuzz-base/base-builder
RUN apt-get update && apt-get install -y --no-install-recommends \
      ninja-build zip libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev nlohmann-json3-dev \
      liburdfdom-dev libtinyxml2-dev libassimp-dev \
    && rm -rf /var/lib/apt/lists/*
COPY . $SRC/octoguard
WORKDIR $SRC/octoguard
COPY .clusterfuzzlite/build.sh $SRC/
