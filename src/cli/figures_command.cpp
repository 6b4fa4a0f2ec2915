// snell figures --out DIR [--only NAME...] [--width W] [--quick]: every comparison figure of
// the shading-methods lecture (figure_table.h), rendered from scenes/figures/ as labelled
// PNGs, with DIR/index.html (each figure and its one-line caption) and DIR/figures.json (the
// numbers each figure prints or is judged by, its render time, what is not available).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "commands.h"
#include "figure_table.h"
#include "scene_input.h"
#include "snell/core/error.h"
#include "snell/core/text_file.h"

namespace snell::cli {

namespace {

namespace fs = std::filesystem;

struct FiguresArgs {
    std::string out;
    std::vector<std::string> only;
    int width = 0;  // 0: 320, or 96 with --quick
    bool quick = false, list = false;
    int threads = 0;
    std::string scenes = SNELL_FIGURE_SCENES;
};

std::string htmlEscape(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '&')
            out += "&amp;";
        else
            out += c;
    }
    return out;
}

std::string figureTitle(const FigureDefinition& figure) {
    return "fig. " + std::to_string(figure.number) + ": " + figure.title;
}

struct Rendered {
    const FigureDefinition* figure = nullptr;
    int width = 0, height = 0;
    double seconds = 0.0;
    FigureResult result;
};

std::string indexHtml(const std::vector<Rendered>& rendered,
                      const std::vector<const FigureDefinition*>& unavailable,
                      const FiguresArgs& args) {
    std::ostringstream html;
    html << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>snell: shading "
            "lecture figures</title>\n<style>body{background:#111;color:#ddd;font-family:sans-"
            "serif;max-width:80em;margin:auto}img{max-width:100%}figure{margin:2em 0}"
            "</style></head><body>\n<h1>Shading lecture figures</h1>\n<p>Rendered by "
            "<code>snell figures"
         << (args.quick ? " --quick" : "") << "</code> at " << args.width
         << " pixels a panel (docs/figures.md).</p>\n";
    for (const Rendered& r : rendered) {
        html << "<figure id=\"" << r.figure->name << "\"><img src=\"" << r.figure->name
             << ".png\" alt=\"" << htmlEscape(figureTitle(*r.figure)) << "\">\n<figcaption><b>"
             << htmlEscape(figureTitle(*r.figure)) << ".</b> " << htmlEscape(r.figure->caption);
        if (!r.figure->missingPanels.empty())
            html << " <i>Not available yet: " << htmlEscape(r.figure->missingPanels) << ".</i>";
        html << "</figcaption></figure>\n";
    }
    if (!unavailable.empty()) {
        html << "<h2>Not available</h2>\n<ul>\n";
        for (const FigureDefinition* f : unavailable)
            html << "<li><b>" << htmlEscape(figureTitle(*f))
                 << "</b>: " << htmlEscape(f->unavailable) << "</li>\n";
        html << "</ul>\n";
    }
    html << "</body></html>\n";
    return html.str();
}

std::string figuresJson(const std::vector<Rendered>& rendered,
                        const std::vector<const FigureDefinition*>& unavailable,
                        const FiguresArgs& args, double totalSeconds) {
    nlohmann::ordered_json json;
    json["quick"] = args.quick;
    json["panel_width"] = args.width;
    json["total_seconds"] = totalSeconds;
    nlohmann::ordered_json figures = nlohmann::ordered_json::array();
    for (const Rendered& r : rendered) {
        nlohmann::ordered_json f;
        f["number"] = r.figure->number;
        f["name"] = r.figure->name;
        f["file"] = r.figure->name + ".png";
        f["caption"] = r.figure->caption;
        f["width"] = r.width;
        f["height"] = r.height;
        f["seconds"] = r.seconds;
        if (!r.figure->missingPanels.empty()) f["missing_panels"] = r.figure->missingPanels;
        nlohmann::ordered_json numbers = nlohmann::ordered_json::object();
        for (const auto& [key, value] : r.result.numbers) numbers[key] = value;
        f["numbers"] = numbers;
        figures.push_back(f);
    }
    json["figures"] = figures;
    nlohmann::ordered_json missing = nlohmann::ordered_json::array();
    for (const FigureDefinition* f : unavailable)
        missing.push_back({{"number", f->number}, {"name", f->name}, {"reason", f->unavailable}});
    json["not_available"] = missing;
    return json.dump(2) + "\n";
}

int listFigures() {
    for (const FigureDefinition& f : figureTable()) {
        std::printf("%2d %-20s %s\n", f.number, f.name.c_str(),
                    f.build ? f.caption.c_str() : ("not available: " + f.unavailable).c_str());
        if (f.build && !f.missingPanels.empty())
            std::printf("   %-20s not available yet: %s\n", "", f.missingPanels.c_str());
    }
    return 0;
}

int runFigures(FiguresArgs args) {
    if (args.list) return listFigures();
    if (args.out.empty()) throw UserError("--out DIR is required (or --list)");
    if (args.width == 0) args.width = args.quick ? 96 : 320;
    const std::vector<FigureDefinition>& table = figureTable();

    std::vector<const FigureDefinition*> selected, unavailable;
    std::set<std::string> wanted(args.only.begin(), args.only.end());
    for (const std::string& name : wanted) {
        bool known = false;
        for (const FigureDefinition& f : table) known = known || f.name == name;
        if (!known) {
            std::string names;
            for (const FigureDefinition& f : table) names += (names.empty() ? "" : ", ") + f.name;
            throw UserError("--only: unknown figure \"" + name + "\" (known: " + names + ")");
        }
    }
    for (const FigureDefinition& f : table) {
        if (!wanted.empty() && !wanted.count(f.name)) continue;
        if (!f.build) {
            if (!wanted.empty())
                throw UserError("--only: figure \"" + f.name +
                                "\" is not available: " + f.unavailable);
            unavailable.push_back(&f);
        } else {
            selected.push_back(&f);
        }
    }
    if (!fs::is_directory(args.scenes))
        throw UserError("--scenes: no folder " + args.scenes +
                        " (the figure scenes, scenes/figures)");
    std::error_code error;
    fs::create_directories(args.out, error);
    if (error || !fs::is_directory(args.out))
        throw UserError("--out: cannot create the folder " + args.out);

    FigureSettings settings;
    settings.width = args.width;
    settings.quick = args.quick;
    settings.threads = args.threads;
    settings.sceneDir = args.scenes;
    const auto start = std::chrono::steady_clock::now();
    std::vector<Rendered> rendered;
    for (const FigureDefinition* f : selected) {
        const auto figureStart = std::chrono::steady_clock::now();
        Rendered r;
        r.figure = f;
        r.result = f->build(settings);
        const Image image = composeFigure(r.result.rows, figureTitle(*f));
        const std::string path = (fs::path(args.out) / (f->name + ".png")).string();
        writeImage(path, image);
        r.width = image.width;
        r.height = image.height;
        r.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - figureStart).count();
        std::printf("fig. %2d %-20s %5.2f s  %s (%dx%d)\n", f->number, f->name.c_str(), r.seconds,
                    path.c_str(), image.width, image.height);
        if (!f->missingPanels.empty())
            std::printf("        %-20s not available yet: %s\n", "", f->missingPanels.c_str());
        std::fflush(stdout);
        rendered.push_back(std::move(r));
    }
    for (const FigureDefinition* f : unavailable)
        std::printf("fig. %2d %-20s not available: %s\n", f->number, f->name.c_str(),
                    f->unavailable.c_str());
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    writeTextFile((fs::path(args.out) / "index.html").string(),
                  indexHtml(rendered, unavailable, args));
    writeTextFile((fs::path(args.out) / "figures.json").string(),
                  figuresJson(rendered, unavailable, args, total));
    std::printf("%zu figures in %.1f s; %zu not available; wrote %s/index.html and figures.json\n",
                rendered.size(), total, unavailable.size(), args.out.c_str());
    return 0;
}

}  // namespace

Command addFiguresCommand(CLI::App& app) {
    auto args = std::make_shared<FiguresArgs>();
    CLI::App* sub = app.add_subcommand(
        "figures",
        "Render every comparison figure of the shading-methods lecture from scenes/figures/ as "
        "labelled PNGs, with index.html and figures.json (docs/figures.md)");
    sub->add_option("--out", args->out, "Output folder (created if missing)");
    sub->add_option("--only", args->only, "Render only these figures (names from --list)");
    sub->add_option("--width", args->width, "Panel width in pixels (default 320; 96 with --quick)")
        ->check(CLI::Range(48, 4096));
    sub->add_flag("--quick", args->quick, "Small panels and few Monte Carlo samples (CI)");
    sub->add_flag("--list", args->list, "List the figures, available or not, and exit");
    sub->add_option("--scenes", args->scenes, "Folder of the figure scenes")->capture_default_str();
    addThreadsOption(sub, args->threads);
    return [args] { return runFigures(*args); };
}

}  // namespace snell::cli
