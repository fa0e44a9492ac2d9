// SPDX-License-Identifier: MIT
// fsd-dataset: rendered training data for the CenterNet cone detector, and its evaluation
// on a held-back rendered test set through cv::dnn, beside the classical colour detector.
//
//   fsd-dataset render   --out DIR [--split train|test] [--frames N] [--input 512x320]
//   fsd-dataset evaluate --model cones.onnx [--split test|validation] [--frames N] [--max-range 15]
//                        [--score-threshold T | --sweep T1,T2,...] [--json FILE]
//
// render writes DIR/images.u8 (N frames of H x W x 3 BGR bytes at the network input size,
// resized like cv::dnn::blobFromImage does), DIR/labels.csv (one row per cone, network
// input pixels) and DIR/meta.txt; tools/train/ reads them. The test split uses other
// seeds (so other cone layouts, backgrounds, lighting) than the training split. evaluate
// renders its split at camera resolution; decoder settings (the score threshold) are chosen
// on the validation split (a third seed), the figures are reported on the test split.
// --sweep runs the net once per frame and prints the net's precision / recall per class for
// each listed threshold (counts only), for choosing the threshold in one pass.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cone_scene.hpp"
#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/depth_cluster.hpp"
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/opencv_views.hpp"
#include "json.hpp"

namespace {

using namespace fsd;

// Train, held-back test, and a validation split for choosing decoder settings (so nothing
// is tuned on the test split).
constexpr std::uint32_t kTrainSeed = 1, kTestSeed = 1000, kValidationSeed = 2000;

// What the commands write (printed after the option list).
constexpr const char* kNotes =
    "render writes DIR/images.u8, labels.csv, meta.txt and previews; evaluate prints precision /\n"
    "recall of the net and the colour detector (--json FILE: also as JSON).\n"
    "Exit codes: 0 ok, 1 rendering or the model failed, 2 usage error or an output that cannot\n"
    "be written (checked before the work; the message names the path and why).\n";

/// An output that could not be written: the message names it and why, exit 2.
int output_error(const std::string& why) {
  std::fprintf(stderr, "fsd-dataset: %s\n", why.c_str());
  return fsd::app::kExitOutput;
}

const char* class_name(ConeColor c) {
  switch (c) {
    case ConeColor::blue: return "blue";
    case ConeColor::yellow: return "yellow";
    case ConeColor::orange_small: return "orange_small";
    case ConeColor::orange_big: return "orange_big";
    case ConeColor::unknown: break;
  }
  return "unknown";
}

int render(const std::string& out_dir, const std::string& split, int frames, int in_w, int in_h) {
  if (const std::string why = fsd::app::prepare_output_dir(out_dir); !why.empty()) return output_error(why);
  app::ConeSceneGenerator gen(false);
  std::ofstream images(out_dir + "/images.u8", std::ios::binary);
  std::ofstream labels(out_dir + "/labels.csv");
  labels << "frame,class,x0,y0,x1,y1,ignore,range_m";
  for (std::size_t k = 0; k < perception::kMaxConeKeypoints; ++k) labels << ",k" << k << "x,k" << k << "y";
  labels << "\n";
  const std::uint32_t seed = split == "train" ? kTrainSeed : kTestSeed;
  app::SceneFrame f;
  cv::Mat small;
  long cones = 0;
  for (int i = 0; i < frames; ++i) {
    if (Status s = gen.generate(seed, static_cast<std::uint32_t>(i), f); !s.ok()) {
      std::fprintf(stderr, "error: frame %d: %s\n", i, s.to_string().c_str());
      return 1;
    }
    cv::resize(f.image, small, cv::Size(in_w, in_h), 0, 0, cv::INTER_LINEAR);
    images.write(reinterpret_cast<const char*>(small.data), static_cast<std::streamsize>(small.total() * 3));
    if (const std::string png = out_dir + "/preview_" + std::to_string(i) + ".png"; i < 6 && !cv::imwrite(png, f.image))
      return output_error("cannot write " + png);
    const double sx = static_cast<double>(in_w) / f.image.cols, sy = static_cast<double>(in_h) / f.image.rows;
    for (const auto& l : f.labels) {
      const auto& b = l.truth.box;
      char row[128];
      std::snprintf(row, sizeof row, "%d,%d,%.3f,%.3f,%.3f,%.3f,%d,%.3f", i, static_cast<int>(l.colour), b.x0 * sx,
                    b.y0 * sy, b.x1 * sx, b.y1 * sy, l.ignore ? 1 : 0, l.range_m);
      labels << row;
      const std::size_t model_count = perception::ConeKeypointModel::of(perception::cone_size(l.colour)).count;
      for (std::size_t k = 0; k < perception::kMaxConeKeypoints; ++k) {
        if (k < model_count && l.truth.keypoint_valid[k]) {
          std::snprintf(row, sizeof row, ",%.3f,%.3f", l.truth.keypoints[k].x() * sx, l.truth.keypoints[k].y() * sy);
          labels << row;
        } else {
          labels << ",nan,nan";
        }
      }
      labels << "\n";
      cones += l.ignore ? 0 : 1;
    }
  }
  const std::string meta = "frames " + std::to_string(frames) + "\nwidth " + std::to_string(in_w) + "\nheight " +
                           std::to_string(in_h) + "\nseed " + std::to_string(seed) + "\n";
  for (std::string why : {fsd::app::close_checked(images, out_dir + "/images.u8"),
                          fsd::app::close_checked(labels, out_dir + "/labels.csv"),
                          fsd::app::write_text_file(out_dir + "/meta.txt", meta)})
    if (!why.empty()) return output_error(why);
  std::printf("%s: %d frames, %ld labelled cones (plus ignored ones) -> %s\n", split.c_str(), frames, cones,
              out_dir.c_str());
  return 0;
}

double iou(const perception::BoundingBox& a, const perception::BoundingBox& b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (w <= 0 || h <= 0) return 0.0;
  const double i = w * h;
  return i / (a.width() * a.height() + b.width() * b.height() - i);
}

/// Per-detector tallies on the test set.
struct Tally {
  std::array<long, 4> tp{}, fp{}, fn{};
  long matched = 0, colour_ok = 0;
  std::vector<double> keypoint_err_px;  ///< scaled to 1920 x 1200
  std::array<std::vector<double>, 5> position_err_m;  ///< by range bin
  std::array<long, 5> fitted{}, truths{};
  std::vector<double> ms;
};
constexpr std::array<double, 6> kBins{2, 5, 10, 15, 20, 25.01};

int bin_of(double r) {
  for (int b = 0; b < 5; ++b)
    if (r < kBins[static_cast<std::size_t>(b + 1)]) return b;
  return 4;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Greedy IoU matching (by score) of one frame's detections to its labels.
/// `clusterer` null: no ConeFitter positions (the threshold sweep only needs the counts).
void score_frame(const app::SceneFrame& f, const std::vector<perception::Detection>& dets, double max_range_m,
                 const perception::PinholeCamera& cam, perception::DepthClusterer* clusterer, Tally& t) {
  const perception::ConeFitter fitter = perception::ConeFitter::create(cam).value();
  std::vector<std::size_t> order(dets.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dets[a].score > dets[b].score; });
  std::vector<char> used(f.labels.size(), 0);
  const double kp_scale = 1920.0 / f.image.cols;
  for (std::size_t di : order) {
    const auto& d = dets[di];
    std::size_t best = f.labels.size();
    double best_iou = 0.5;
    for (std::size_t j = 0; j < f.labels.size(); ++j) {
      const double v = iou(d.box, f.labels[j].truth.box);
      if (!used[j] && v >= best_iou) best_iou = v, best = j;
    }
    const int dc = static_cast<int>(d.colour());
    if (best == f.labels.size()) {
      // Unmatched: counted when its size says it is within the range limit.
      const double h_m = perception::ConeKeypointModel::of(perception::cone_size(d.colour())).geometry.height_m;
      const double r = cam.intrinsics.fy * h_m / std::max(1.0, d.box.height());
      if (r <= max_range_m && dc < 4) ++t.fp[static_cast<std::size_t>(dc)];
      continue;
    }
    used[best] = 1;
    const app::SceneLabel& l = f.labels[best];
    if (l.ignore) continue;
    const int lc = static_cast<int>(l.colour);
    // Position through depth clustering + ConeFitter, every range.
    if (clusterer) {
      const auto depth = clusterer->estimate(vision::depth_view(f.depth), d.box, &cam);
      const auto fit = fitter.fit(d, perception::cone_size(d.colour()), depth.status.ok() ? depth.depth_m : NAN);
      if (fit.status.ok()) {
        t.position_err_m[static_cast<std::size_t>(bin_of(l.range_m))].push_back((fit.position - l.base).head<2>().norm());
        ++t.fitted[static_cast<std::size_t>(bin_of(l.range_m))];
      }
    }
    if (l.range_m > max_range_m) continue;
    ++t.matched;
    if (dc == lc) {
      ++t.colour_ok;
      ++t.tp[static_cast<std::size_t>(lc)];
      const std::size_t n = perception::ConeKeypointModel::of(perception::cone_size(l.colour)).count;
      for (std::size_t k = 0; k < n; ++k)
        if (d.keypoint_valid[k] && l.truth.keypoint_valid[k])
          t.keypoint_err_px.push_back((d.keypoints[k] - l.truth.keypoints[k]).norm() * kp_scale);
    } else {
      if (dc < 4) ++t.fp[static_cast<std::size_t>(dc)];
      ++t.fn[static_cast<std::size_t>(lc)];
    }
  }
  for (std::size_t j = 0; j < f.labels.size(); ++j) {
    const auto& l = f.labels[j];
    if (l.ignore) continue;
    ++t.truths[static_cast<std::size_t>(bin_of(l.range_m))];
    if (!used[j] && l.range_m <= max_range_m) ++t.fn[static_cast<std::size_t>(l.colour)];
  }
}

double precision(const Tally& t, std::size_t c) {
  return t.tp[c] + t.fp[c] ? double(t.tp[c]) / double(t.tp[c] + t.fp[c]) : NAN;
}
double recall(const Tally& t, std::size_t c) {
  return t.tp[c] + t.fn[c] ? double(t.tp[c]) / double(t.tp[c] + t.fn[c]) : NAN;
}
double colour_accuracy(const Tally& t) { return t.matched ? double(t.colour_ok) / double(t.matched) : NAN; }

void print_tally(const char* name, const Tally& t, app::Json& json) {
  std::printf("%s\n  class         precision  recall   (tp/fp/fn)\n", name);
  app::Json o;
  for (int c = 0; c < 4; ++c) {
    const auto i = static_cast<std::size_t>(c);
    const double p = precision(t, i), r = recall(t, i);
    std::printf("  %-13s %8.3f  %7.3f   (%ld/%ld/%ld)\n", class_name(static_cast<ConeColor>(c)), p, r, t.tp[i], t.fp[i],
                t.fn[i]);
    o[std::string("precision_") + class_name(static_cast<ConeColor>(c))] = p;
    o[std::string("recall_") + class_name(static_cast<ConeColor>(c))] = r;
  }
  const double colour = colour_accuracy(t);
  std::printf("  colour accuracy of IoU-matched cones: %.2f %% (%ld)\n", 100.0 * colour, t.matched);
  std::printf("  keypoint error (1920x1200 px): median %.2f, p90 %.2f (%zu keypoints)\n", median(t.keypoint_err_px),
              percentile(t.keypoint_err_px, 0.9), t.keypoint_err_px.size());
  std::printf("  ConeFitter position error by range (median m, fitted/labelled):\n");
  for (int b = 0; b < 5; ++b) {
    const auto i = static_cast<std::size_t>(b);
    std::printf("    %4.0f-%-4.0f m: %.3f  (%ld/%ld)\n", kBins[i], std::floor(kBins[i + 1]), median(t.position_err_m[i]),
                t.fitted[i], t.truths[i]);
    o["position_error_m_median_" + std::to_string(static_cast<int>(kBins[i])) + "_" +
      std::to_string(static_cast<int>(kBins[i + 1])) + "m"] = median(t.position_err_m[i]);
  }
  if (!t.ms.empty()) std::printf("  detect time per frame (incl. resize; loaded machine): median %.1f ms\n", median(t.ms));
  o["colour_accuracy"] = colour;
  o["keypoint_error_px_median"] = median(t.keypoint_err_px);
  o["detect_ms_median"] = median(t.ms);
  json[name] = std::move(o);
}

const char* split_name(std::uint32_t seed) { return seed == kTestSeed ? "held-back test" : "validation"; }

/// The shipped model's options, with the decoder threshold replaced when `score_threshold` >= 0.
vision::CenterNetDetectorOptions net_options(float score_threshold) {
  vision::CenterNetDetectorOptions options = vision::cone_net_options();
  if (score_threshold >= 0.0f) options.decoder.score_threshold = score_threshold;
  return options;
}

std::unique_ptr<vision::CenterNetDetector> load_net(const std::string& model,
                                                    const vision::CenterNetDetectorOptions& options) {
  auto net = vision::CenterNetDetector::load(model, options);
  if (net) return std::move(*net);
  std::fprintf(stderr, "error: %s\n", net.error().to_string().c_str());
  return nullptr;
}

int evaluate(const std::string& model, int frames, double max_range_m, std::uint32_t seed, float score_threshold,
             const std::string& json_path) {
  const vision::CenterNetDetectorOptions options = net_options(score_threshold);
  auto net = load_net(model, options);
  if (!net) return 1;
  vision::ColourConeDetector classical;
  perception::DepthClusterer clusterer;
  app::ConeSceneGenerator gen(true);
  Tally tn, tc, tn_plain, tc_plain;
  app::SceneFrame f;
  std::vector<perception::Detection> dets;
  for (int i = 0; i < frames; ++i) {
    if (Status s = gen.generate(seed, static_cast<std::uint32_t>(i), f); !s.ok()) {
      std::fprintf(stderr, "error: frame %d: %s\n", i, s.to_string().c_str());
      return 1;
    }
    const auto& cam = gen.camera(f.camera).camera();
    for (int which = 0; which < 2; ++which) {
      perception::ConeDetector& det = which == 0 ? static_cast<perception::ConeDetector&>(*net) : classical;
      const auto t0 = std::chrono::steady_clock::now();
      if (Status s = det.detect(vision::image_view(f.image), dets); !s.ok()) {
        std::fprintf(stderr, "error: frame %d: %s\n", i, s.to_string().c_str());
        return 1;
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      Tally& t = which == 0 ? tn : tc;
      t.ms.push_back(ms);
      score_frame(f, dets, max_range_m, cam, &clusterer, t);
      if (f.plain) score_frame(f, dets, max_range_m, cam, &clusterer, which == 0 ? tn_plain : tc_plain);
    }
  }
  app::Json json = {{"model", model}, {"frames", frames}, {"max_range_m", max_range_m}, {"seed", seed},
                    {"score_threshold", static_cast<double>(options.decoder.score_threshold)}};
  std::printf("%s split (seed %u): %d frames, score threshold %.2f, P/R at IoU 0.5 up to %.0f m\n",
              split_name(seed), seed, frames, options.decoder.score_threshold, max_range_m);
  print_tally("net", tn, json);
  print_tally("classical", tc, json);
  std::printf("-- plain renderer background only (what fsd-sim shows) --\n");
  print_tally("net_plain", tn_plain, json);
  print_tally("classical_plain", tc_plain, json);
  if (json_path.empty()) return 0;
  if (const std::string why = fsd::app::write_text_file(json_path, app::json_text(json) + "\n"); !why.empty()) return output_error(why);
  return 0;
}

/// Runs the net once per frame at the lowest threshold and scores each threshold of
/// `thresholds` on the detections at or above it (the decoder's peaks do not depend on the
/// threshold, so this equals one evaluate run per threshold, without the render and
/// inference cost of each). Only the counts: no ConeFitter, no classical detector.
int sweep(const std::string& model, int frames, double max_range_m, std::uint32_t seed,
          const std::vector<float>& thresholds, const std::string& json_path) {
  const float lowest = *std::min_element(thresholds.begin(), thresholds.end());
  auto net = load_net(model, net_options(lowest));
  if (!net) return 1;
  // Depth is not scored here, but rendering it draws from OpenCV's generator, which the
  // scene's sensor noise also uses: without it the frames would differ from evaluate's.
  app::ConeSceneGenerator gen(true);
  std::vector<Tally> tallies(thresholds.size());
  app::SceneFrame f;
  std::vector<perception::Detection> dets, kept;
  for (int i = 0; i < frames; ++i) {
    if (Status s = gen.generate(seed, static_cast<std::uint32_t>(i), f); !s.ok()) {
      std::fprintf(stderr, "error: frame %d: %s\n", i, s.to_string().c_str());
      return 1;
    }
    if (Status s = net->detect(vision::image_view(f.image), dets); !s.ok()) {
      std::fprintf(stderr, "error: frame %d: %s\n", i, s.to_string().c_str());
      return 1;
    }
    const auto& cam = gen.camera(f.camera).camera();
    for (std::size_t k = 0; k < thresholds.size(); ++k) {
      kept.clear();
      for (const auto& d : dets)
        if (d.score >= thresholds[k]) kept.push_back(d);
      score_frame(f, kept, max_range_m, cam, nullptr, tallies[k]);
    }
  }
  std::printf("%s split (seed %u): %d frames, net precision / recall at IoU 0.5 up to %.0f m per score threshold\n",
              split_name(seed), seed, frames, max_range_m);
  std::printf("threshold");
  for (int c = 0; c < 4; ++c) std::printf("  %-13s", class_name(static_cast<ConeColor>(c)));
  std::printf("  colour\n");
  app::Json json = {{"model", model}, {"frames", frames}, {"max_range_m", max_range_m}, {"seed", seed}};
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    const Tally& t = tallies[k];
    std::printf("%9.2f", thresholds[k]);
    app::Json o;
    for (std::size_t c = 0; c < 4; ++c) {
      std::printf("  %.3f / %.3f ", precision(t, c), recall(t, c));
      o[std::string("precision_") + class_name(static_cast<ConeColor>(c))] = precision(t, c);
      o[std::string("recall_") + class_name(static_cast<ConeColor>(c))] = recall(t, c);
    }
    std::printf("  %.4f\n", colour_accuracy(t));
    o["colour_accuracy"] = colour_accuracy(t);
    char key[32];
    std::snprintf(key, sizeof key, "threshold_%.2f", static_cast<double>(thresholds[k]));
    json[key] = std::move(o);
  }
  if (json_path.empty()) return 0;
  if (const std::string why = fsd::app::write_text_file(json_path, app::json_text(json) + "\n"); !why.empty()) return output_error(why);
  return 0;
}

/// --input WxH: two positive integers.
CLI::Validator image_size() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        int w = 0, h = 0;
        char rest = 0;
        if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &rest) != 2 || w <= 0 || h <= 0)
          return "must be WxH, e.g. 512x320, got '" + v + "'";
        return {};
      },
      "WxH");
}

// A score threshold: strictly between 0 and 1 (the net's scores are probabilities).
CLI::Validator threshold() {
  return fsd::app::number_in(std::nextafter(0.0, 1.0), std::nextafter(1.0, 0.0), "a number in (0, 1)");
}

struct RenderArgs {
  std::string out, split = "train", input = "512x320";
  int frames = 3000;
};

struct EvaluateArgs {
  std::string model, split = "test", json;
  int frames = 600;
  double max_range = 15.0;
  float score_threshold = -1.0f;  // < 0: cone_net_options()'s
  std::vector<float> sweep;
};

int evaluate_command(const EvaluateArgs& a) {
  const std::uint32_t seed = a.split == "validation" ? kValidationSeed : kTestSeed;
  if (!a.json.empty())
    if (const std::string why = fsd::app::check_output_file(a.json); !why.empty()) return output_error(why);
  if (!a.sweep.empty()) return sweep(a.model, a.frames, a.max_range, seed, a.sweep, a.json);
  return evaluate(a.model, a.frames, a.max_range, seed, a.score_threshold, a.json);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-dataset: rendered training data for the CenterNet cone detector, and its evaluation",
               "fsd-dataset"};
  fsd::app::configure(app, kNotes);
  RenderArgs r;
  auto* render_cmd = app.add_subcommand("render", "render a training or test split");
  render_cmd->add_option("--out", r.out, "output folder")->required();
  render_cmd->add_option("--split", r.split, "train|test (default train)")->check(fsd::app::one_of({"train", "test"}));
  render_cmd->add_option("--frames", r.frames, "frames (default 3000)")->check(fsd::app::integer_in(1, 10000000));
  render_cmd->add_option("--input", r.input, "network input size (default 512x320)")->check(image_size());
  EvaluateArgs e;
  auto* eval_cmd = app.add_subcommand("evaluate", "precision / recall of the net and the colour detector");
  eval_cmd->add_option("--model", e.model, "the ONNX model")->required();
  eval_cmd->add_option("--split", e.split, "test|validation (default test)")->check(fsd::app::one_of({"test", "validation"}));
  eval_cmd->add_option("--frames", e.frames, "frames (default 600)")->check(fsd::app::integer_in(1, 10000000));
  eval_cmd->add_option("--max-range", e.max_range, "cones up to M metres count (default 15)")
      ->check(fsd::app::number_in(std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                  "a number > 0 [m]"));
  auto* score = eval_cmd->add_option("--score-threshold", e.score_threshold, "the net's score threshold")->check(threshold());
  eval_cmd->add_option("--sweep", e.sweep, "T1,T2,...: precision / recall per threshold, in one pass")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(threshold())
      ->excludes(score);
  eval_cmd->add_option("--json", e.json, "also write the figures as JSON");
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  if (render_cmd->parsed()) {
    int w = 0, h = 0;
    std::sscanf(r.input.c_str(), "%dx%d", &w, &h);  // checked by image_size()
    return render(r.out, r.split, r.frames, w, h);
  }
  return evaluate_command(e);
}
