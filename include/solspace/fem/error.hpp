#pragma once
// Failures of meshing and solving. Both are runtime failures of one model
// evaluation (the design is recorded as failed with the message), not bad
// input: a design variable can make a geometry unmeshable or a system singular.
#include "solspace/core/error.hpp"

namespace solspace::fem {

// The mesh could not be built, or an element is inverted or degenerate.
class MeshError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

// The stiffness matrix is singular or too ill-conditioned to trust: the model
// is not supported against rigid-body motion, or part of it is disconnected.
class SingularSystemError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

}  // namespace solspace::fem

namespace solspace::fem {

// Constraints that contradict each other: a node tied to two rigid bodies, or
// both tied to a rigid body and given its own prescribed displacement.
class ConstraintError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

}  // namespace solspace::fem
