#include "agents/nn/mlp.h"

#include <cassert>
#include <stdexcept>

namespace airpilot::agents::nn {
namespace {

template <typename T>
using RowVectorMap = Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>;
template <typename T>
using ConstRowVectorMap = Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>;

}  // namespace

MlpLayout MakeMlpLayout(int input_size, const std::vector<int>& hidden_sizes, int output_size,
                        int parameter_offset) {
  if (input_size < 1 || output_size < 1) {
    throw std::logic_error("MakeMlpLayout: input and output sizes must be positive");
  }
  MlpLayout layout;
  layout.input_size = input_size;
  layout.output_size = output_size;
  layout.parameter_offset = parameter_offset;
  int offset = parameter_offset;
  int inputs = input_size;
  for (size_t l = 0; l <= hidden_sizes.size(); ++l) {
    const bool hidden = l < hidden_sizes.size();
    const int outputs = hidden ? hidden_sizes[l] : output_size;
    if (outputs < 1) throw std::logic_error("MakeMlpLayout: layer sizes must be positive");
    DenseLayer layer;
    layer.inputs = inputs;
    layer.outputs = outputs;
    layer.weight_offset = offset;
    layer.bias_offset = offset + inputs * outputs;
    layer.tanh = hidden;
    layout.layers.push_back(layer);
    offset = layer.bias_offset + outputs;
    inputs = outputs;
  }
  layout.parameter_count = offset - parameter_offset;
  return layout;
}

template <typename T>
MlpWorkspace<T> MakeMlpWorkspace(const MlpLayout& layout, int capacity) {
  MlpWorkspace<T> ws;
  ws.capacity = capacity;
  for (const DenseLayer& layer : layout.layers) {
    ws.activations.push_back(Batch<T>::Zero(capacity, layer.outputs));
    ws.deltas.push_back(Batch<T>::Zero(capacity, layer.outputs));
  }
  return ws;
}

template <typename T>
void MlpForward(const MlpLayout& layout, const T* parameters, const ConstBatchRef<T>& input,
                MlpWorkspace<T>& ws) {
  const int n = static_cast<int>(input.rows());
  assert(n <= ws.capacity && input.cols() == layout.input_size);
  for (size_t l = 0; l < layout.layers.size(); ++l) {
    const DenseLayer& d = layout.layers[l];
    const Eigen::Map<const Batch<T>> w(parameters + d.weight_offset, d.outputs, d.inputs);
    const ConstRowVectorMap<T> b(parameters + d.bias_offset, d.outputs);
    auto out = ws.activations[l].topRows(n);
    if (l == 0) {
      out.noalias() = input * w.transpose();
    } else {
      out.noalias() = ws.activations[l - 1].topRows(n) * w.transpose();
    }
    out.rowwise() += b;
    if (d.tanh) out = out.array().tanh();
  }
}

template <typename T>
void MlpBackward(const MlpLayout& layout, const T* parameters, const ConstBatchRef<T>& input,
                 const ConstBatchRef<T>& output_gradient, MlpWorkspace<T>& ws, T* gradients,
                 Batch<T>* input_gradient) {
  const int n = static_cast<int>(input.rows());
  const int last = static_cast<int>(layout.layers.size()) - 1;
  assert(output_gradient.rows() == n && output_gradient.cols() == layout.output_size);
  {
    auto delta = ws.deltas[last].topRows(n);
    delta = output_gradient;
    if (layout.layers[last].tanh) {
      delta.array() *= (T(1) - ws.activations[last].topRows(n).array().square());
    }
  }
  for (int l = last; l >= 0; --l) {
    const DenseLayer& d = layout.layers[l];
    const auto delta = ws.deltas[l].topRows(n);
    Eigen::Map<Batch<T>> gw(gradients + d.weight_offset, d.outputs, d.inputs);
    if (l == 0) {
      gw.noalias() = delta.transpose() * input;
    } else {
      gw.noalias() = delta.transpose() * ws.activations[l - 1].topRows(n);
    }
    RowVectorMap<T>(gradients + d.bias_offset, d.outputs) = delta.colwise().sum();
    const Eigen::Map<const Batch<T>> w(parameters + d.weight_offset, d.outputs, d.inputs);
    if (l > 0) {
      auto previous = ws.deltas[l - 1].topRows(n);
      previous.noalias() = delta * w;
      // tanh'(z) = 1 - tanh(z)^2, from the stored activation.
      if (layout.layers[l - 1].tanh) {
        previous.array() *= (T(1) - ws.activations[l - 1].topRows(n).array().square());
      }
    } else if (input_gradient != nullptr) {
      input_gradient->topRows(n).noalias() = delta * w;
    }
  }
}

template MlpWorkspace<float> MakeMlpWorkspace<float>(const MlpLayout&, int);
template MlpWorkspace<double> MakeMlpWorkspace<double>(const MlpLayout&, int);
template void MlpForward<float>(const MlpLayout&, const float*, const ConstBatchRef<float>&,
                                MlpWorkspace<float>&);
template void MlpForward<double>(const MlpLayout&, const double*, const ConstBatchRef<double>&,
                                 MlpWorkspace<double>&);
template void MlpBackward<float>(const MlpLayout&, const float*, const ConstBatchRef<float>&,
                                 const ConstBatchRef<float>&, MlpWorkspace<float>&, float*,
                                 Batch<float>*);
template void MlpBackward<double>(const MlpLayout&, const double*, const ConstBatchRef<double>&,
                                  const ConstBatchRef<double>&, MlpWorkspace<double>&, double*,
                                  Batch<double>*);

}  // namespace airpilot::agents::nn
