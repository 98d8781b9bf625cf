// Vocabulary types of the continuation engine.
#pragma once
#include <Eigen/Core>
#include <complex>

namespace cont {
using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using CVec = Eigen::VectorXcd;
using CMat = Eigen::MatrixXcd;
using Complex = std::complex<double>;
/// Read-only view of a vector (a model's state or parameters); binds to Vec, segments and maps.
using CVecRef = Eigen::Ref<const Vec>;
/// Writable view of a vector (a model's output).
using VecRef = Eigen::Ref<Vec>;
/// Writable view of a matrix (a Jacobian).
using MatRef = Eigen::Ref<Mat>;
}  // namespace cont
