#pragma once
// A chi-square goodness-of-fit harness for direction samplers.
//
// The method is the one of pbrt-v4 (src/pbrt/bsdfs_test.cpp) and Mitsuba 3
// (python/mitsuba/chi2.py), written afresh:
//  1. Draw N directions from the sampler; histogram them over the full sphere in
//     cells that are uniform in (cos theta, phi), so every cell has the same solid
//     angle. Samples that the sampler rejects (returns nullopt) go to one extra
//     "lost" cell.
//  2. Integrate the sampler's claimed density over each cell numerically (nested
//     adaptive Simpson in (theta, phi), with the sin(theta) Jacobian) to get the
//     expected counts; the lost cell expects N (1 - integral of the pdf).
//  3. Pool the cells whose expected count is below a minimum (5: the usual rule for
//     the chi-square approximation of Pearson's statistic), compute
//     X^2 = sum (observed - expected)^2 / expected over the remaining cells and the
//     pool, with dof = cells - 1.
//  4. p = Q(dof / 2, X^2 / 2), the upper regularised incomplete gamma function.
//     Reject the null hypothesis "the sampler draws from pdf" if p is below the
//     significance level, Sidak-corrected for the number of tests run:
//     1 - (1 - level)^(1 / numTests). A sample in a cell whose expected count is 0
//     rejects at once.
// Everything is deterministic: sample i draws its numbers from SampleStream(seed, 0, i).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "snell/core/math.h"
#include "snell/sampling/rng.h"

namespace snell::stat {

// Regularised incomplete gamma functions P(a, x) = gamma(a, x) / Gamma(a) and
// Q = 1 - P, for a > 0, x >= 0: the series for x < a + 1, the continued fraction for
// Q otherwise (Abramowitz & Stegun 6.5.29 and 6.5.31; Numerical Recipes 6.2 uses the
// same split). Both converge to double precision within a few hundred terms for the
// arguments a chi-square test produces.
namespace detail {
inline double gammaSeriesP(double a, double x) {
    // P(a, x) = e^-x x^a / Gamma(a + 1) * sum_n x^n / ((a + 1) ... (a + n)).
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 1000; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::abs(term) < std::abs(sum) * 1e-17) break;
    }
    return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

inline double gammaContinuedFractionQ(double a, double x) {
    // Q(a, x) = e^-x x^a / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)),
    // evaluated with the modified Lentz method.
    constexpr double tiny = 1e-300;
    double b = x + 1.0 - a;
    double c = 1.0 / tiny;
    double d = 1.0 / b;
    double h = d;
    for (int i = 1; i < 1000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-16) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}
}  // namespace detail

inline double regularizedGammaP(double a, double x) {
    if (x <= 0.0) return 0.0;
    if (x < a + 1.0) return detail::gammaSeriesP(a, x);
    return 1.0 - detail::gammaContinuedFractionQ(a, x);
}

inline double regularizedGammaQ(double a, double x) {
    if (x <= 0.0) return 1.0;
    if (x < a + 1.0) return 1.0 - detail::gammaSeriesP(a, x);
    return detail::gammaContinuedFractionQ(a, x);
}

// P(X^2 >= statistic) for a chi-square variable with dof degrees of freedom.
inline double chiSquarePValue(double statistic, int dof) {
    return regularizedGammaQ(0.5 * dof, 0.5 * statistic);
}

// Per-test level so that numTests independent tests reject a true hypothesis with
// probability familyLevel in total (Sidak correction).
inline double sidakSignificance(double familyLevel, int numTests) {
    return -std::expm1(std::log1p(-familyLevel) / numTests);
}

// Adaptive Simpson quadrature of f over [a, b]: `panels` equal panels first (so
// that a narrow peak between the first nodes is not missed), each refined until
// the Richardson error estimate is below its share of absTol.
template <class F>
double adaptiveSimpson(const F& f, double a, double b, double absTol, int panels = 8,
                       int maxDepth = 16) {
    struct Recursion {
        const F& f;
        int maxDepth;
        double run(double a, double b, double fa, double fm, double fb, double whole, double tol,
                   int depth) const {
            const double m = 0.5 * (a + b);
            const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
            const double flm = f(lm), frm = f(rm);
            const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
            const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
            const double delta = left + right - whole;
            if (depth >= maxDepth || std::abs(delta) <= 15.0 * tol) {
                return left + right + delta / 15.0;
            }
            return run(a, m, fa, flm, fm, left, 0.5 * tol, depth + 1) +
                   run(m, b, fm, frm, fb, right, 0.5 * tol, depth + 1);
        }
    };
    const Recursion recursion{f, maxDepth};
    const double h = (b - a) / panels;
    double sum = 0.0;
    double fa = f(a);
    for (int i = 0; i < panels; ++i) {
        const double x0 = a + i * h;
        const double x1 = i + 1 == panels ? b : a + (i + 1) * h;
        const double xm = 0.5 * (x0 + x1);
        const double fm = f(xm), fb = f(x1);
        const double whole = (x1 - x0) / 6.0 * (fa + 4.0 * fm + fb);
        sum += recursion.run(x0, x1, fa, fm, fb, whole, absTol / panels, 0);
        fa = fb;
    }
    return sum;
}

struct ChiSquareOptions {
    int cosThetaBins = 20;  // cells in cos(theta) over [-1, 1]
    int phiBins = 40;       // cells in phi over [0, 2 pi)
    std::uint64_t sampleCount = 200000;
    double minExpected = 5.0;    // pool cells expecting fewer samples than this
    double significance = 0.01;  // per-test level, already corrected (sidakSignificance)
    std::uint64_t seed = 1;
    // Absolute tolerance of each cell's pdf integral, in units of probability.
    double integrationTolerance = 1e-9;
};

struct ChiSquareResult {
    bool passed = false;
    double statistic = 0.0;
    int dof = 0;
    double pValue = 0.0;
    double significance = 0.0;
    double pdfIntegral = 0.0;       // integral of the pdf over the sphere
    std::uint64_t lostSamples = 0;  // sampler returned nullopt
    int pooledCells = 0;
    std::string message;  // why it failed, or empty
};

inline std::ostream& operator<<(std::ostream& os, const ChiSquareResult& r) {
    os << (r.passed ? "passed" : "FAILED") << ": X^2=" << r.statistic << " dof=" << r.dof
       << " p=" << r.pValue << " (level " << r.significance << "), pdf integral " << r.pdfIntegral
       << ", lost " << r.lostSamples << ", pooled " << r.pooledCells;
    if (!r.message.empty()) os << ": " << r.message;
    return os;
}

namespace detail {
inline Vec3 sphericalDirection(double theta, double phi) {
    const double s = std::sin(theta);
    return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
}

// Pearson's statistic with pooling of low-expectation cells, as pbrt-v4 does: cells
// sorted by expected count; those below the minimum go into one pool, which keeps
// absorbing cells until it reaches the minimum itself.
inline void pearson(const std::vector<double>& observed, const std::vector<double>& expected,
                    double minExpected, std::uint64_t sampleCount, ChiSquareResult& r) {
    std::vector<std::size_t> order(observed.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return expected[a] < expected[b]; });
    double pooledObserved = 0.0, pooledExpected = 0.0, statistic = 0.0;
    int cells = 0;
    for (std::size_t i : order) {
        if (expected[i] == 0.0) {
            // Even one sample there would reject; pbrt-v4 tolerates up to N 1e-5 of them
            // for rounding at cell borders, and so do we.
            if (observed[i] > static_cast<double>(sampleCount) * 1e-5) {
                std::ostringstream msg;
                msg << observed[i] << " samples in cell " << i << " whose expected count is 0";
                r.message = msg.str();
                return;
            }
        } else if (expected[i] < minExpected ||
                   (pooledExpected > 0.0 && pooledExpected < minExpected)) {
            pooledObserved += observed[i];
            pooledExpected += expected[i];
            ++r.pooledCells;
        } else {
            const double d = observed[i] - expected[i];
            statistic += d * d / expected[i];
            ++cells;
        }
    }
    if (pooledExpected > 0.0) {
        const double d = pooledObserved - pooledExpected;
        statistic += d * d / pooledExpected;
        ++cells;
    }
    r.statistic = statistic;
    r.dof = cells - 1;  // the counts sum to N; no parameters were fitted
    if (r.dof < 1) {
        r.message = "fewer than 2 usable cells";
        return;
    }
    r.pValue = chiSquarePValue(statistic, r.dof);
    r.passed = std::isfinite(r.pValue) && r.pValue >= r.significance;
    if (!r.passed) r.message = "p-value below the significance level";
}
}  // namespace detail

// sample(SampleStream&) -> std::optional<Vec3> (a unit direction, or nullopt when the
// sampler rejects); pdf(const Vec3&) -> double, per unit solid angle.
template <class Sampler, class Pdf>
ChiSquareResult chiSquareTest(const Sampler& sample, const Pdf& pdf,
                              const ChiSquareOptions& options = {}) {
    const int nt = options.cosThetaBins, np = options.phiBins;
    const std::size_t cellCount = static_cast<std::size_t>(nt) * np;
    const std::size_t lostCell = cellCount;  // the extra cell
    std::vector<double> observed(cellCount + 1, 0.0), expected(cellCount + 1, 0.0);
    ChiSquareResult r;
    r.significance = options.significance;

    for (std::uint64_t i = 0; i < options.sampleCount; ++i) {
        SampleStream stream(options.seed, 0, i);
        const std::optional<Vec3> w = sample(stream);
        if (!w || !isFinite(*w)) {
            observed[lostCell] += 1.0;
            continue;
        }
        const double cosTheta = std::clamp(w->z, -1.0, 1.0);
        double phi = std::atan2(w->y, w->x);
        if (phi < 0.0) phi += 2.0 * kPi;
        const int ti = std::clamp(static_cast<int>((cosTheta + 1.0) * 0.5 * nt), 0, nt - 1);
        const int pj = std::clamp(static_cast<int>(phi / (2.0 * kPi) * np), 0, np - 1);
        observed[static_cast<std::size_t>(ti) * np + pj] += 1.0;
    }
    r.lostSamples = static_cast<std::uint64_t>(observed[lostCell]);

    const double n = static_cast<double>(options.sampleCount);
    double total = 0.0;
    for (int ti = 0; ti < nt; ++ti) {
        // Cell ti covers cos(theta) in [c0, c1]: theta from acos(c1) to acos(c0).
        const double c0 = -1.0 + 2.0 * ti / nt, c1 = -1.0 + 2.0 * (ti + 1) / nt;
        const double theta0 = std::acos(std::clamp(c1, -1.0, 1.0));
        const double theta1 = std::acos(std::clamp(c0, -1.0, 1.0));
        for (int pj = 0; pj < np; ++pj) {
            const double phi0 = 2.0 * kPi * pj / np, phi1 = 2.0 * kPi * (pj + 1) / np;
            const double tol = options.integrationTolerance;
            const double p = adaptiveSimpson(
                [&](double theta) {
                    const double s = std::sin(theta);
                    if (s <= 0.0) return 0.0;
                    return s * adaptiveSimpson(
                                   [&](double phi) {
                                       const double v = pdf(detail::sphericalDirection(theta, phi));
                                       return std::isfinite(v) ? v : 0.0;
                                   },
                                   phi0, phi1, tol / (theta1 - theta0), 4);
                },
                theta0, theta1, tol, 8);
            expected[static_cast<std::size_t>(ti) * np + pj] = n * p;
            total += p;
        }
    }
    r.pdfIntegral = total;
    // Probability mass the pdf does not account for must be the sampler's rejections.
    expected[lostCell] = n * std::max(0.0, 1.0 - total);
    if (total > 1.0 + 1e-3) {
        std::ostringstream msg;
        msg << "pdf integrates to " << total << " > 1";
        r.message = msg.str();
        return r;
    }
    detail::pearson(observed, expected, options.minExpected, options.sampleCount, r);
    return r;
}

}  // namespace snell::stat
