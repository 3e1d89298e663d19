#pragma once
// Every field of EngineConfig (engine.h) once, in the model image's order, as X(path, last):
// `last` is the last valid enumerator of an enum field and 0 for any other. The model image
// encodes and decodes the config with these lists (model_image.cc: the wire type follows the
// field's type) and the CLI names the fields a model and the options disagree on
// (host/cli/options.cc). A new field goes into the list of the image version that adds it.

/// The fields of a version 1 image.
#define BECKON_CONFIG_FIELDS_V1(X)                       \
  X(descriptor.evolution, Evolution::kPeronaMalik)       \
  X(descriptor.evolution_steps, 0)                       \
  X(descriptor.pm_lambda, 0)                             \
  X(descriptor.ranges.coord_min[0], 0)                   \
  X(descriptor.ranges.coord_min[1], 0)                   \
  X(descriptor.ranges.coord_min[2], 0)                   \
  X(descriptor.ranges.coord_max[0], 0)                   \
  X(descriptor.ranges.coord_max[1], 0)                   \
  X(descriptor.ranges.coord_max[2], 0)                   \
  X(descriptor.ranges.frame_min, 0)                      \
  X(descriptor.ranges.frame_max, 0)                      \
  X(gng.eps_b, 0)                                        \
  X(gng.eps_n, 0)                                        \
  X(gng.lambda, 0)                                       \
  X(gng.alpha, 0)                                        \
  X(gng.beta, 0)                                         \
  X(gng.max_age, 0)                                      \
  X(gng.decay, ErrorDecay::kInsertionSteps)              \
  X(gng.removal, IsolatedRemoval::kOnePerStep)           \
  X(learner.step_len, 0)                                 \
  X(learner.delta_max_rad, 0)                            \
  X(learner.radius, Radius::kLarge)                      \
  X(learner.strict_q, 0)                                 \
  X(learner.retrain_on_miss, 0)                          \
  X(learner.init_heading, InitHeading::kRandom)          \
  X(learner.knn_k[0], 0)                                 \
  X(learner.knn_k[1], 0)                                 \
  X(learner.knn_k[2], 0)                                 \
  X(max_abs_coordinate_m, 0)                             \
  X(max_abs_descriptor, 0)

/// The fields version 2 added (image::Layout::has_step).
#define BECKON_CONFIG_FIELDS_V2(X)                       \
  X(learner.rule, UpdateRule::kMonotone)                 \
  X(learner.spread, Spread::kShared)                     \
  X(learner.search, HeadingSearch::kRegion)              \
  X(learner.step_growth, 0)                              \
  X(learner.step_shrink, 0)                              \
  X(learner.step_min, 0)                                 \
  X(learner.step_max, 0)                                 \
  X(learner.world_half_extent, 0)

/// The fields version 3 added (issue 10: the descriptor frame).
#define BECKON_CONFIG_FIELDS_V3(X)                       \
  X(descriptor.frame, DescriptorFrame::kBody)

/// The fields version 4 added (spec §4's alternative medium rules).
#define BECKON_CONFIG_FIELDS_V4(X)                       \
  X(learner.medium, MediumRule::kAllWithin)

/// The fields version 5 added (the region search, HeadingSearch::kRegion).
#define BECKON_CONFIG_FIELDS_V5(X)                       \
  X(learner.region_settle, 0)                            \
  X(learner.region_widen, 0)

/// The fields version 6 added (the statistics descriptor, DescriptorKind::kStatistics).
#define BECKON_CONFIG_FIELDS_V6(X)                       \
  X(descriptor.kind, DescriptorKind::kStatistics)        \
  BECKON_CONFIG_FIELDS_FEATURES(X, offset)               \
  BECKON_CONFIG_FIELDS_FEATURES(X, scale)

/// The 20 entries of one array of the statistics descriptor's scaling.
#define BECKON_CONFIG_FIELDS_FEATURES(X, array)                                                 \
  X(descriptor.features.array[0], 0) X(descriptor.features.array[1], 0)                          \
  X(descriptor.features.array[2], 0) X(descriptor.features.array[3], 0)                          \
  X(descriptor.features.array[4], 0) X(descriptor.features.array[5], 0)                          \
  X(descriptor.features.array[6], 0) X(descriptor.features.array[7], 0)                          \
  X(descriptor.features.array[8], 0) X(descriptor.features.array[9], 0)                          \
  X(descriptor.features.array[10], 0) X(descriptor.features.array[11], 0)                        \
  X(descriptor.features.array[12], 0) X(descriptor.features.array[13], 0)                        \
  X(descriptor.features.array[14], 0) X(descriptor.features.array[15], 0)                        \
  X(descriptor.features.array[16], 0) X(descriptor.features.array[17], 0)                        \
  X(descriptor.features.array[18], 0) X(descriptor.features.array[19], 0)
