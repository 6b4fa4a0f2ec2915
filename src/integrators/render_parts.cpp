#include "snell/integrators/render_parts.h"

#include <algorithm>
#include <optional>

#include "snell/core/error.h"

namespace snell {

namespace {

// What is wrong with one cell of the grid that the parts' edges cut the image into: samples
// missing (between `before` and `after`, either of which may be absent), or two parts
// holding the same samples.
struct CellProblem {
    bool overlap = false;
    SampleRange samples;                 // missing, or held twice
    const RenderPart* before = nullptr;  // the part ending where the missing samples start
    const RenderPart* after = nullptr;   // the part starting where they end
    bool operator==(const CellProblem&) const = default;
};

// The sorted, distinct edges of the parts along one axis, with 0 and the image side.
std::vector<int> edges(const std::vector<RenderPart>& parts, int side, bool xAxis) {
    std::vector<int> out{0, side};
    for (const RenderPart& part : parts) {
        out.push_back(std::clamp(xAxis ? part.rect.x0 : part.rect.y0, 0, side));
        out.push_back(std::clamp(xAxis ? part.rect.x1 : part.rect.y1, 0, side));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// The problem of the cell `cell` (none: nothing missing or doubled), walking the parts that
// hold it in order of their ranges: the first overlap, else the first gap.
std::optional<CellProblem> problemOf(const std::vector<const RenderPart*>& sorted,
                                     const PixelRect& cell, const SampleRange& all) {
    std::uint64_t next = all.begin;  // the first sample not yet held
    const RenderPart* last = nullptr;
    std::optional<CellProblem> gap;
    for (const RenderPart* part : sorted) {
        if (!part->rect.contains(cell)) continue;
        if (part->samples.begin < next)
            return CellProblem{
                true, {part->samples.begin, std::min(next, part->samples.end)}, last, part};
        if (part->samples.begin > next && !gap)
            gap = CellProblem{false, {next, part->samples.begin}, last, part};
        next = part->samples.end;
        last = part;
    }
    if (next < all.end && !gap) gap = CellProblem{false, {next, all.end}, last, nullptr};
    return gap;
}

std::string missingMessage(const CellProblem& problem, const PixelRect& pixels, bool sampled) {
    const std::string where = toString(pixels);
    if (!problem.before && !problem.after)
        return "missing pixels " + where + ": no part holds them" +
               (sampled ? " (samples " + toString(problem.samples) + ")" : "");
    if (!sampled)  // cannot happen: one range, so a part holding the pixels holds all of it
        return "missing pixels " + where;
    std::string message = "missing samples " + toString(problem.samples) + " of pixels " + where;
    if (problem.before && problem.after)
        return message + ": " + problem.before->name + " ends at " +
               std::to_string(problem.before->samples.end) + " but " + problem.after->name +
               " starts at " + std::to_string(problem.after->samples.begin);
    if (problem.before)
        return message + ": " + problem.before->name + " ends at " +
               std::to_string(problem.before->samples.end) + " and no part holds the rest";
    return message + ": " + problem.after->name + " starts at " +
           std::to_string(problem.after->samples.begin) + " and no part holds the samples before";
}

}  // namespace

SampleRange checkPartCoverage(const std::vector<RenderPart>& parts, int width, int height,
                              bool sampled) {
    SNELL_CHECK(!parts.empty());
    const PixelRect image = PixelRect::whole(width, height);
    SampleRange all = parts.front().samples;
    for (const RenderPart& part : parts) {
        if (part.rect.empty() || !image.contains(part.rect))
            throw UserError(SourceLocation{part.name, "", 0, 0},
                            "its pixels " + toString(part.rect) + " are not inside the " +
                                std::to_string(width) + "x" + std::to_string(height) + " image");
        all.begin = std::min(all.begin, part.samples.begin);
        all.end = std::max(all.end, part.samples.end);
    }
    std::vector<const RenderPart*> sorted;
    for (const RenderPart& part : parts) sorted.push_back(&part);
    std::stable_sort(sorted.begin(), sorted.end(), [](const RenderPart* a, const RenderPart* b) {
        return a->samples.begin < b->samples.begin;
    });

    const std::vector<int> xs = edges(parts, width, true), ys = edges(parts, height, false);
    const std::size_t columns = xs.size() - 1, rows = ys.size() - 1;
    auto cellRect = [&](std::size_t i, std::size_t j) {
        return PixelRect{xs[i], xs[i + 1], ys[j], ys[j + 1]};
    };
    std::vector<std::optional<CellProblem>> problems(columns * rows);
    for (std::size_t j = 0; j < rows; ++j)
        for (std::size_t i = 0; i < columns; ++i)
            problems[j * columns + i] = problemOf(sorted, cellRect(i, j), all);

    // Overlaps first: a part that holds samples twice also stretches the range the others
    // then seem to miss.
    for (const std::optional<CellProblem>& problem : problems) {
        if (problem && problem->overlap) {
            const RenderPart& a = *problem->before;
            const RenderPart& b = *problem->after;
            const std::string pixels = toString(intersection(a.rect, b.rect));
            if (!sampled)
                throw UserError("overlapping parts: " + a.name + " (pixels " + toString(a.rect) +
                                ") and " + b.name + " (pixels " + toString(b.rect) +
                                ") both hold pixels " + pixels +
                                " (each pixel may come from one part)");
            throw UserError("overlapping sample ranges: " + a.name + " has " + toString(a.samples) +
                            " and " + b.name + " has " + toString(b.samples) + " of pixels " +
                            pixels + " (each sample may be counted once)");
        }
    }
    for (std::size_t j = 0; j < rows; ++j) {
        for (std::size_t i = 0; i < columns; ++i) {
            const std::optional<CellProblem>& problem = problems[j * columns + i];
            if (!problem) continue;
            // Grow the rectangle right, then down, over cells with the same problem.
            std::size_t iEnd = i + 1, jEnd = j + 1;
            while (iEnd < columns && problems[j * columns + iEnd] == problem) ++iEnd;
            auto rowSame = [&](std::size_t row) {
                for (std::size_t c = i; c < iEnd; ++c)
                    if (problems[row * columns + c] != problem) return false;
                return true;
            };
            while (jEnd < rows && rowSame(jEnd)) ++jEnd;
            throw UserError(
                missingMessage(*problem, PixelRect{xs[i], xs[iEnd], ys[j], ys[jEnd]}, sampled));
        }
    }
    return all;
}

}  // namespace snell
