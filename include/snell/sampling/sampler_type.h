#pragma once
// The two samplers of Monte Carlo paths (sampling/rng.h), apart so that the scene can name
// one without the sampler's code.
namespace snell {

enum class SamplerType { Independent, Sobol };

constexpr const char* toString(SamplerType type) {
    return type == SamplerType::Sobol ? "sobol" : "independent";
}

}  // namespace snell
