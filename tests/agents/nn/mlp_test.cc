#include "agents/nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"

namespace airpilot::agents::nn {
namespace {

template <typename T>
Vector<T> RandomVector(int n, Rng& rng, double scale = 1.0) {
  Vector<T> v(n);
  for (int i = 0; i < n; ++i) v(i) = static_cast<T>(scale * rng.Normal());
  return v;
}

template <typename T>
Batch<T> RandomBatch(int rows, int cols, Rng& rng) {
  Batch<T> b(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) b(i, j) = static_cast<T>(rng.Normal());
  }
  return b;
}

// Loss = sum of weights .* output, so that dLoss/dOutput = weights.
double WeightedOutput(const MlpLayout& layout, const Vector<double>& params,
                      const Batch<double>& input, const Batch<double>& weights) {
  MlpWorkspace<double> ws = MakeMlpWorkspace<double>(layout, static_cast<int>(input.rows()));
  MlpForward<double>(layout, params.data(), input, ws);
  return (MlpOutput(ws, static_cast<int>(input.rows())).array() * weights.array()).sum();
}

TEST(MlpLayoutTest, CountsAndOffsetsFollowTorchLinear) {
  const MlpLayout layout = MakeMlpLayout(3, {64, 64}, 4, 10);
  ASSERT_EQ(layout.layers.size(), 3u);
  EXPECT_EQ(layout.parameter_count, 3 * 64 + 64 + 64 * 64 + 64 + 64 * 4 + 4);
  EXPECT_EQ(layout.layers[0].weight_offset, 10);
  EXPECT_EQ(layout.layers[0].bias_offset, 10 + 3 * 64);
  EXPECT_EQ(layout.layers[1].weight_offset, 10 + 3 * 64 + 64);
  EXPECT_TRUE(layout.layers[0].tanh);
  EXPECT_TRUE(layout.layers[1].tanh);
  EXPECT_FALSE(layout.layers[2].tanh);
  EXPECT_EQ(layout.parameter_offset + layout.parameter_count,
            layout.layers[2].bias_offset + layout.layers[2].outputs);
}

TEST(MlpLayoutTest, RejectsEmptyLayers) {
  EXPECT_THROW(MakeMlpLayout(0, {4}, 1), std::logic_error);
  EXPECT_THROW(MakeMlpLayout(2, {0}, 1), std::logic_error);
  EXPECT_THROW(MakeMlpLayout(2, {4}, 0), std::logic_error);
}

TEST(MlpTest, ForwardMatchesAHandComputedNet) {
  // 2 -> 1 tanh -> 1 linear: y = v tanh(w . x + b) + c.
  const MlpLayout layout = MakeMlpLayout(2, {1}, 1);
  Vector<double> p(layout.parameter_count);
  p << 0.5, -1.0, 0.25, 2.0, -0.5;  // w = (0.5, -1), b = 0.25, v = 2, c = -0.5
  Batch<double> x(2, 2);
  x << 1.0, 2.0, -3.0, 0.5;
  MlpWorkspace<double> ws = MakeMlpWorkspace<double>(layout, 4);
  MlpForward<double>(layout, p.data(), x, ws);
  EXPECT_DOUBLE_EQ(MlpOutput(ws, 2)(0, 0), 2.0 * std::tanh(0.5 - 2.0 + 0.25) - 0.5);
  EXPECT_DOUBLE_EQ(MlpOutput(ws, 2)(1, 0), 2.0 * std::tanh(-1.5 - 0.5 + 0.25) - 0.5);
}

TEST(MlpTest, LinearNetWithoutHiddenLayers) {
  const MlpLayout layout = MakeMlpLayout(2, {}, 1);
  Vector<double> p(3);
  p << 2.0, -3.0, 1.0;
  Batch<double> x(1, 2);
  x << 4.0, 1.0;
  MlpWorkspace<double> ws = MakeMlpWorkspace<double>(layout, 1);
  MlpForward<double>(layout, p.data(), x, ws);
  EXPECT_DOUBLE_EQ(MlpOutput(ws, 1)(0, 0), 8.0 - 3.0 + 1.0);
}

TEST(MlpTest, GradientsMatchFiniteDifferencesInDouble) {
  Rng rng(7);
  const MlpLayout layout = MakeMlpLayout(3, {5, 4}, 2, 3);  // offset 3: a slice of a larger vector
  const int n = 6;
  Vector<double> params = RandomVector<double>(3 + layout.parameter_count, rng, 0.7);
  const Batch<double> input = RandomBatch<double>(n, 3, rng);
  const Batch<double> weights = RandomBatch<double>(n, 2, rng);

  MlpWorkspace<double> ws = MakeMlpWorkspace<double>(layout, 8);
  MlpForward<double>(layout, params.data(), input, ws);
  Vector<double> grad = Vector<double>::Constant(params.size(), -99.0);
  Batch<double> input_grad = Batch<double>::Zero(8, 3);
  MlpBackward<double>(layout, params.data(), input, weights, ws, grad.data(), &input_grad);

  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(grad(k), -99.0) << "wrote outside its slice";
  for (int k = 3; k < params.size(); ++k) {
    Vector<double> plus = params, minus = params;
    plus(k) += h;
    minus(k) -= h;
    const double fd = (WeightedOutput(layout, plus, input, weights) -
                       WeightedOutput(layout, minus, input, weights)) /
                      (2 * h);
    EXPECT_NEAR(grad(k), fd, 1e-7 * (1.0 + std::abs(fd))) << "parameter " << k;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) {
      Batch<double> plus = input, minus = input;
      plus(i, j) += h;
      minus(i, j) -= h;
      const double fd = (WeightedOutput(layout, params, plus, weights) -
                         WeightedOutput(layout, params, minus, weights)) /
                        (2 * h);
      EXPECT_NEAR(input_grad(i, j), fd, 1e-7 * (1.0 + std::abs(fd))) << i << "," << j;
    }
  }
}

TEST(MlpTest, FloatAgreesWithDouble) {
  Rng rng(3);
  const MlpLayout layout = MakeMlpLayout(3, {64, 64}, 4);
  const Vector<double> pd = RandomVector<double>(layout.parameter_count, rng, 0.2);
  const Batch<double> xd = RandomBatch<double>(64, 3, rng);
  const Batch<double> gd = RandomBatch<double>(64, 4, rng);
  const Vector<float> pf = pd.cast<float>();
  const Batch<float> xf = xd.cast<float>();
  const Batch<float> gf = gd.cast<float>();

  MlpWorkspace<double> wsd = MakeMlpWorkspace<double>(layout, 64);
  MlpWorkspace<float> wsf = MakeMlpWorkspace<float>(layout, 64);
  MlpForward<double>(layout, pd.data(), xd, wsd);
  MlpForward<float>(layout, pf.data(), xf, wsf);
  EXPECT_LT((MlpOutput(wsd, 64).cast<float>() - MlpOutput(wsf, 64)).cwiseAbs().maxCoeff(), 1e-5);
  Vector<double> grad_d(layout.parameter_count);
  Vector<float> grad_f(layout.parameter_count);
  MlpBackward<double>(layout, pd.data(), xd, gd, wsd, grad_d.data());
  MlpBackward<float>(layout, pf.data(), xf, gf, wsf, grad_f.data());
  EXPECT_LT((grad_d.cast<float>() - grad_f).cwiseAbs().maxCoeff(),
            1e-5 * (1.0 + grad_d.cwiseAbs().maxCoeff()));
}

TEST(MlpTest, FewerRowsThanCapacityUseTheTopRows) {
  Rng rng(11);
  const MlpLayout layout = MakeMlpLayout(3, {8}, 2);
  const Vector<float> p = RandomVector<float>(layout.parameter_count, rng);
  const Batch<float> x = RandomBatch<float>(5, 3, rng);
  MlpWorkspace<float> big = MakeMlpWorkspace<float>(layout, 64);
  MlpWorkspace<float> exact = MakeMlpWorkspace<float>(layout, 5);
  MlpForward<float>(layout, p.data(), x, big);
  MlpForward<float>(layout, p.data(), x, exact);
  EXPECT_EQ(MlpOutput(big, 5), MlpOutput(exact, 5));
}

}  // namespace
}  // namespace airpilot::agents::nn
