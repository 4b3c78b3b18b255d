#include "params/names.h"
#include <algorithm>
#include <cctype>

namespace musa {

std::string canonicalName(std::string_view name) {
    std::string r(name);
    for (char &c : r)
        if (c == ' ' || c == '-') c = '_';
    return r;
}

std::string canonicalLowerName(std::string_view name) {
    std::string r = canonicalName(name);
    for (char &c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
    return r;
}

size_t editDistance(std::string_view a, std::string_view b) {
    // Rows i - 2, i - 1 and i of the table (optimal string alignment: insertions,
    // deletions, substitutions, and swaps of two neighbouring letters, each one edit).
    std::vector<size_t> prev2(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearestName(std::string_view name, const std::vector<std::string> &candidates) {
    std::string c = canonicalName(name);
    std::string best;
    size_t bestD = SIZE_MAX;
    for (const auto &cand : candidates) {
        size_t d = editDistance(c, canonicalName(cand));
        if (d < bestD) {
            bestD = d;
            best = cand;
        }
    }
    // Plausible: at most a third of the letters differ (at least one edit allowed).
    size_t limit = std::max<size_t>(1, (c.size() + 2) / 3);
    return bestD <= limit ? best : std::string();
}

std::string didYouMean(std::string_view name, const std::vector<std::string> &candidates) {
    std::string n = nearestName(name, candidates);
    return n.empty() ? std::string() : " (did you mean \"" + n + "\"?)";
}

std::string didYouMeanOrList(std::string_view name, const std::vector<std::string> &candidates, size_t maxListed) {
    std::string near = didYouMean(name, candidates);
    if (!near.empty() || candidates.empty()) return near;
    std::vector<std::string> names;
    for (const auto &c : candidates) names.push_back(canonicalName(c));
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    std::string list;
    for (size_t i = 0; i < names.size() && i < maxListed; ++i) list += (i ? ", " : "") + names[i];
    if (names.size() > maxListed) list += ", ...";
    return " (known keys here: " + list + ")";
}

}  // namespace musa
