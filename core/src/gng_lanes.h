#pragma once
// Node-parallel nearest-node search of gng.cc for x86-64 hosts (internal to the core).
//
// Weights are stored in blocks of 16 nodes, component-major inside a block (gng.h), so W
// consecutive nodes' component k load as one vector at a constant offset. Lane i of a block performs exactly the scalar loop's operations in its order (four
// accumulators over the terms k = l mod 4, then (s0 + s1) + (s2 + s3); -ffp-contract=off), so
// every distance has the bits SquaredDistanceStrided gives on the Cortex-M.
//
// The AVX-512 and AVX2 kernels live in their own translation units, compiled with -mavx512f
// / -mavx2 (a GCC vector type gets its machine mode from the flags of the whole unit, not
// from a function's target attribute). Those units include nothing that defines an inline
// function, so no wide-instruction copy of shared code can reach the rest of the program.

#include <cstddef>
#include <cstdint>

namespace beckon::gng::lanes {

/// s1 / s2 as slot indices (-1 = none) and their squared distances.
struct Result {
  std::int32_t s1;
  std::int32_t s2;
  float d1;
  float d2;
};

/// Every kernel: x = the 20 input components; w = stride / 16 blocks of 20 x 16 floats;
/// alive = stride bytes (0 = free); dist = stride floats of scratch; stride a multiple of 16.
using Kernel = void (*)(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist,
                        Result* out);

void Nearest16(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out);
void Nearest8(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out);
void Nearest4(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out);

/// GNG step 4: in w (stride / 16 blocks of 20 x 16 floats), node `winner` moves by
/// w += eps_b * (x - w) and every node whose bit is set in `row` (the winner's adjacency row,
/// 32 nodes a word) by w += eps_n * (x - w); the other nodes keep their bits. Each lane does
/// the scalar update's operations, so the result is the scalar loop's, node by node.
using MoveKernel = void (*)(float* w, const float* x, const std::uint32_t* row, std::size_t stride, std::size_t winner,
                            float eps_b, float eps_n);

void Move16(float* w, const float* x, const std::uint32_t* row, std::size_t stride, std::size_t winner, float eps_b,
            float eps_n);
void Move8(float* w, const float* x, const std::uint32_t* row, std::size_t stride, std::size_t winner, float eps_b,
           float eps_n);
void Move4(float* w, const float* x, const std::uint32_t* row, std::size_t stride, std::size_t winner, float eps_b,
           float eps_n);

/// GNG step 8: p[i] *= keep for i < n (the errors' decay), kW at a time.
using ScaleKernel = void (*)(float* p, std::size_t n, float keep);

void Scale16(float* p, std::size_t n, float keep);
void Scale8(float* p, std::size_t n, float keep);
void Scale4(float* p, std::size_t n, float keep);

}  // namespace beckon::gng::lanes
