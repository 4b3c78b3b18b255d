// Name handling shared by the scene loader: darts spelling normalisation and
// "did you mean" suggestions.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace musa {

/// darts spells names with underscores (2021), spaces or hyphens (2022): all three
/// normalise to underscores, so "path tracer nee", "path-tracer-nee" and
/// "path_tracer_nee" are one name.
std::string canonicalName(std::string_view name);
/// canonicalName in lower case, for names whose case does not matter ("Beckmann", "BK7", "CLAMP").
std::string canonicalLowerName(std::string_view name);

/// Edit distance in which swapping two neighbouring letters is one edit, like an
/// insertion, deletion or substitution (optimal string alignment): "fvo" is 1 from "fov".
size_t editDistance(std::string_view a, std::string_view b);

/// The candidate closest to `name`, or "" if none is plausibly meant.
std::string nearestName(std::string_view name, const std::vector<std::string> &candidates);

/// " (did you mean "x"?)" or "".
std::string didYouMean(std::string_view name, const std::vector<std::string> &candidates);

/// didYouMean's suggestion or, when no candidate is close, " (known keys here: a, b, ...)":
/// the candidates in darts' underscore spelling, sorted, each once, at most `maxListed`.
std::string didYouMeanOrList(std::string_view name, const std::vector<std::string> &candidates,
                             size_t maxListed = 24);

}  // namespace musa
