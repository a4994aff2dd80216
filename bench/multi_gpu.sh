#!/usr/bin/env bash
# The multi-GPU issue's measurements on a node with several GPUs, one rank per GPU (ranks bind
# to GPUs by local rank), each table printed by bench/pipelines.sh:
#   the paper's Table 1 (60 000 / 600 000 / 6 000 000 particles x 512^2 ... 8192^2, GGG, binary
#   swap), Figure 9 (GGG vs GCG vs GCC), Figure 14 (binary tree / binary swap / direct send /
#   radix-k), scaling from 1 GPU to all, and naive versus topology-aware placement.
#   bench/multi_gpu.sh [BUILD_DIR]      (env: GPUS, default the count nvidia-smi lists)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
GPUS=${GPUS:-$(nvidia-smi -L | wc -l)}
run() { EXTRAS=0 REPEAT=${REPEAT:-3} bash bench/pipelines.sh "$BUILD"; }
echo "# $GPUS GPUs: $(nvidia-smi --query-gpu=name --format=csv,noheader | head -1)"
nvidia-smi topo -m || true

echo "## Table 1: GGG, binary swap, one rank per GPU"
for particles in 60000 600000 6000000; do
  RANKS=$GPUS PARTICLES=$particles PIPELINES=ggg \
    SIZES="512x512 1024x1024 2048x2048 4096x4096 8192x8192" run
done
echo "## Figure 9: GGG vs GCG vs GCC"
RANKS=$GPUS SIZES="1024x1024 2048x1024 8192x2048" run
echo "## Figure 14: strategies"
for strategy in binary-tree binary-swap direct-send radix-k; do
  RANKS=$GPUS STRATEGY=$strategy PIPELINES=ggg SIZES="2048x2048 8192x8192" run
done
echo "## Scaling"
for ((ranks = 1; ranks <= GPUS; ranks *= 2)); do
  RANKS=$ranks PIPELINES=ggg SIZES="4096x4096 8192x8192" run
done
echo "## Placement: identity vs auto (measured links)"
for placement in identity auto; do
  RANKS=$GPUS PLACEMENT=$placement PIPELINES=ggg SIZES="8192x8192" run
done
