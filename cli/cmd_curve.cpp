// `lenswave curve smooth|edit|fit`: multiresolution curves (the primer, part 2).
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cli/commands.h"
#include "curves/closed_curve.h"
#include "curves/multires_curve.h"
#include "curves/curve_io.h"
#include "common/io_error.h"

namespace lw::cli {
namespace {

// An open input as a cubic B-spline at the finest level its samples
// support (two samples per control point, at most level 10), by least squares.
curves::MultiresCurve as_multires(const std::vector<curves::Point>& samples, int finest) {
  if (finest < 0) {
    finest = 0;
    while (finest < 10 && curves::function_count(3, finest + 1) * 2 <= static_cast<int>(samples.size())) ++finest;
  }
  return curves::MultiresCurve(3, finest, curves::least_squares_fit(3, finest, samples));
}

// A closed input on the contour wavelets: 4 x 2^J vertices, J the first
// level with as many vertices as the input has points (at most 14).
curves::ClosedMultiresCurve as_closed(const std::vector<curves::Point>& outline, int finest) {
  if (finest < 0) {
    finest = 0;
    while (finest < 14 && (4 << finest) < static_cast<int>(outline.size())) ++finest;
  }
  return curves::ClosedMultiresCurve(outline, finest);
}

bool parse_move(const std::string& s, int* k, curves::Point* d) {
  return std::sscanf(s.c_str(), "%d:%lf,%lf", k, &d->x, &d->y) == 3 && std::isfinite(d->x) && std::isfinite(d->y);
}

template <class F>
void guarded(const std::string& path, F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw IoError(path, e.what());
  }
}

}  // namespace

void add_curve(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "curve",
      "Multiresolution curves: an open input (SVG path or polyline, or \"x y\" text) becomes a cubic\n"
      "endpoint-interpolating B-spline at the finest level its points support, kept as a coarse curve plus wavelet\n"
      "details per level; a closed one (path with Z, polygon, or text whose last point repeats the first) a polygon of\n"
      "4 x 2^J vertices on the contour wavelets of 'lenswave tile' (periodic, linear B-spline). Levels count from\n"
      "the coarsest (0). Output: SVG (a cubic Bezier path; closed: a polygon path) or text samples, by extension.");
  cmd->require_subcommand(1);
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto finest = std::make_shared<int>(-1);
  const auto common = [&](CLI::App* sub) {
    sub->add_option("INPUT", *in, "Curve: .svg or .txt")->required();
    sub->add_option("-o,--output", *out, "Result: .svg or .txt")->required();
    sub->add_option("--finest", *finest, "Finest level J (2^J + 3 control points; default: from the input's density)")
        ->check(CLI::Range(0, 14));
  };

  auto* smooth = cmd->add_subcommand("smooth", "Smooth to a continuous level: 2.5 keeps half of level 2's details");
  common(smooth);
  auto level = std::make_shared<double>(2);
  smooth->add_option("--level", *level, "Continuous level in [0, J] (default 2)");
  smooth->callback([=] {
    check_curve_output(*out);  // before any work
    guarded(*in, [&] {
      bool closed = false;
      const std::vector<curves::Point> points = read_curve(*in, &closed);
      if (closed) {
        write_closed_curve(*out, as_closed(points, *finest).smoothed(*level));
      } else {
        const curves::MultiresCurve c = as_multires(points, *finest);
        write_curve(*out, 3, c.finest(), c.smoothed(*level));
      }
    });
  });

  auto* edit = cmd->add_subcommand(
      "edit", "Edit the sweep (move a control point of level J, keeping the finer detail) or the character\n"
              "(the details from level J up replaced by another curve's, in the curve's own tangent/normal frame)");
  common(edit);
  auto edit_level = std::make_shared<int>(0);
  auto move = std::make_shared<std::string>();
  auto character = std::make_shared<std::string>();
  edit->add_option("--level", *edit_level, "Level J of the edit (default 0: the coarsest)")->check(CLI::NonNegativeNumber);
  edit->add_option("--move", *move, "K:DX,DY: move control point K of level J by (DX, DY)");
  edit->add_option("--character", *character, "Curve whose details (levels >= J) replace the input's");
  edit->callback([=] {
    check_curve_output(*out);  // before any work
    guarded(*in, [&] {
      if (move->empty() == character->empty()) throw std::invalid_argument("give --move K:DX,DY or --character CURVE");
      int k = 0;
      curves::Point delta;
      if (!move->empty() && !parse_move(*move, &k, &delta))
        throw std::invalid_argument("--move wants K:DX,DY, e.g. 2:10,-5");
      bool closed = false;
      const std::vector<curves::Point> points = read_curve(*in, &closed);
      if (closed) {
        if (!character->empty()) throw std::invalid_argument("--character needs an open curve");
        curves::ClosedMultiresCurve c = as_closed(points, *finest);
        c.move_vertex(*edit_level, k, delta);
        write_closed_curve(*out, c.vertices());
        return;
      }
      curves::MultiresCurve c = as_multires(points, *finest);
      if (!move->empty()) {
        c.move_control_point(*edit_level, k, delta);
      } else {
        bool other_closed = false;
        const std::vector<curves::Point> other_points = read_curve(*character, &other_closed);
        if (other_closed) throw std::invalid_argument("--character needs an open curve");
        c.replace_character(as_multires(other_points, c.finest()), *edit_level);
      }
      write_curve(*out, 3, c.finest(), c.control());
    });
  });

  auto* fit = cmd->add_subcommand("fit", "Fit the input within a maximum distance using as few wavelet coefficients as possible");
  common(fit);
  auto tolerance = std::make_shared<double>(1);
  fit->add_option("--tolerance", *tolerance, "Largest distance allowed from an input point to the curve (default 1)")
      ->check(CLI::PositiveNumber);
  fit->callback([=] {
    check_curve_output(*out);  // before any work
    guarded(*in, [&] {
      bool closed = false;
      const std::vector<curves::Point> points = read_curve(*in, &closed);
      long long kept = 0, total = 0;
      double error = 0;
      int finest_level = 0;
      if (closed) {
        const curves::ClosedCurveFit f = curves::fit_closed_curve(points, *tolerance);
        write_closed_curve(*out, f.curve.vertices());
        kept = f.kept, total = f.total, error = f.max_error, finest_level = f.curve.finest();
      } else {
        const curves::CurveFit f = curves::fit_curve(3, points, *tolerance);
        write_curve(*out, 3, f.curve.finest(), f.curve.control());
        kept = f.kept, total = f.total, error = f.max_error, finest_level = f.curve.finest();
      }
      std::printf("{\"coefficients\": %lld, \"of\": %lld, \"max_error\": %.6g, \"finest_level\": %d, \"closed\": %s}\n",
                  kept, total, error, finest_level, closed ? "true" : "false");
    });
  });
}

}  // namespace lw::cli
