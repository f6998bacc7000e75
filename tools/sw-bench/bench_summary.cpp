// printSummary: see bench_summary.h.

#include "sw-bench/bench_summary.h"

#include <string>
#include <utility>
#include <vector>

namespace sw::bench {
namespace {

// A number with `decimals` digits after the point, or "-" when absent or null.
std::string number(const nlohmann::json& value, int decimals) {
  if (!value.is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value.get<double>());
  return text;
}

std::string at(const nlohmann::json& j, const char* key, int decimals) {
  return j.contains(key) ? number(j[key], decimals) : "-";
}

void stageRow(std::FILE* out, const char* name, const nlohmann::json& m) {
  std::fprintf(out, "  %-24s %8s %10s %8s %9s\n", name, at(m, "plan", 2).c_str(),
               at(m, "composite", 2).c_str(), at(m, "warp", 2).c_str(), at(m, "frame", 2).c_str());
}

void peerRow(std::FILE* out, const char* name, const nlohmann::json& value, const char* note) {
  std::fprintf(out, "  %-24s %8s %10s %8s %9s  %s\n", name, "", "", "", number(value, 2).c_str(),
               note);
}

void ratioRow(std::FILE* out, const nlohmann::json& r, const char* key, const char* label,
              int decimals = 2) {
  std::fprintf(out, "  %-52s %7s\n", label, at(r, key, decimals).c_str());
}

void costRow(std::FILE* out, const nlohmann::json& r, const char* key, const char* label,
             int decimals) {
  std::fprintf(out, "  %-34s %14s %14s\n", label,
               at(r["perspective_cost_model"], key, decimals).c_str(),
               at(r["parallel_cost_model"], key, decimals).c_str());
}

std::string text(const nlohmann::json& r, const char* key) {
  return r.contains(key) && r[key].is_string() ? r[key].get<std::string>() : "";
}

// The run's settings, threads and the order each frame visits the renderers.
void printSettings(const nlohmann::json& r, std::FILE* out) {
  const auto& dims = r["dims"];
  std::fprintf(out, "sw-bench: %s (%dx%dx%d), tf %s (%s), %dx%d, %d frames %s deg apart\n",
               text(r, "volume").c_str(), dims[0].get<int>(), dims[1].get<int>(),
               dims[2].get<int>(), text(r, "transfer_function").c_str(),
               r["transfer_function_grey"].get<bool>() ? "grey" : "coloured",
               r["size"][0].get<int>(), r["size"][1].get<int>(), r["frames"].get<int>(),
               number(r["step_deg"], 1).c_str());
  std::fprintf(out,
               "  eye %s volume lengths away, fovy %s deg, parallel view %s high, q %s, "
               "early termination %s\n",
               number(r["eye_distance"], 2).c_str(), number(r["fovy_deg"], 1).c_str(),
               number(r["ortho_height"], 2).c_str(), number(r["quality"], 2).c_str(),
               number(r["early_termination"], 3).c_str());
  const nlohmann::json& vtk = r["vtk"];
  const bool vtkRan = vtk["ran"].get<bool>();
  std::fprintf(out, "threads: shear-warp %d (--threads %d%s), VolPack 1 (single-threaded)",
               r["threads_used"].get<int>(), r["threads"].get<int>(),
               r["threads"].get<int>() == 0 ? " = all cores" : "");
  if (vtkRan) std::fprintf(out, ", VTK %d", vtk["threads_used"].get<int>());
  // The renderers that ran, in the order each frame visits them.
  const std::string scaled =
      r.contains("scaling") ? std::to_string(r["scaling"]["threads_used"].get<int>()) : "";
  const std::vector<std::pair<std::string, std::string>> names = {
      {"shearwarp_perspective", "shear-warp perspective"},
      {"shearwarp_perspective_scaling", "shear-warp perspective " + scaled + " threads"},
      {"shearwarp_parallel", "shear-warp parallel"},
      {"shearwarp_parallel_scaling", "shear-warp parallel " + scaled + " threads"},
      {"volpack_luminance", "VolPack luminance"},
      {"volpack_rgb", "VolPack RGB"},
      {"vtk", "VTK"}};
  std::string order;
  for (const auto& column : r["frame_order"]) {
    for (const auto& [key, name] : names) {
      if (column.get<std::string>() == key) order += (order.empty() ? "" : ", ") + name;
    }
  }
  std::fprintf(out, "\nframe order: %s, interleaved per frame\n", order.c_str());
}

// Median milliseconds per frame and stage, each renderer a row.
void printTimes(const nlohmann::json& r, std::FILE* out) {
  const nlohmann::json& vtk = r["vtk"];
  const bool vtkRan = vtk["ran"].get<bool>();
  std::fprintf(out, "\nmedian ms per frame         %8s %10s %8s %9s\n", "plan", "composite", "warp",
               "frame");
  stageRow(out, "shear-warp perspective", r["perspective_median_ms"]);
  stageRow(out, "shear-warp parallel", r["parallel_median_ms"]);
  if (r.contains("scaling")) {
    const nlohmann::json& t = r["scaling"];
    const std::string n = std::to_string(t["threads_used"].get<int>());
    stageRow(out, ("perspective, " + n + " threads").c_str(), t["perspective_median_ms"]);
    stageRow(out, ("parallel, " + n + " threads").c_str(), t["parallel_median_ms"]);
  }
  const std::string lumSkipped = text(r, "volpack_luminance_skipped");
  const std::string rgbSkipped = text(r, "volpack_rgb_skipped");
  peerRow(out, "VolPack luminance", r["volpack_luminance_median_ms"],
          lumSkipped.empty() ? "(parallel)" : ("skipped: " + lumSkipped).c_str());
  peerRow(out, "VolPack RGB", r["volpack_rgb_median_ms"],
          rgbSkipped.empty() ? "(parallel)" : ("skipped: " + rgbSkipped).c_str());
  if (vtkRan) {
    peerRow(out, "VTK fixed-point", vtk["median_ms"], "(perspective, Render() call)");
  } else {
    peerRow(out, "VTK fixed-point", nullptr, ("skipped: " + text(vtk, "skipped")).c_str());
  }
  std::fprintf(out,
               "  (frame = median of whole frames, plan + composite + warp of one frame; "
               "VolPack and VTK: their whole render)\n");
}

void printRatios(const nlohmann::json& r, std::FILE* out) {
  std::fprintf(out, "\nratios (medians, same run)\n");
  ratioRow(out, r, "ratio_perspective_frame_to_volpack_luminance",
           "perspective frame / VolPack luminance");
  ratioRow(out, r, "ratio_parallel_frame_to_volpack_luminance",
           "parallel frame / VolPack luminance");
  ratioRow(out, r, "ratio_perspective_frame_to_volpack_rgb", "perspective frame / VolPack RGB");
  ratioRow(out, r, "ratio_parallel_frame_to_volpack_rgb", "parallel frame / VolPack RGB");
  ratioRow(out, r, "ratio_perspective_composite_to_volpack_luminance",
           "perspective composite / VolPack luminance");
  ratioRow(out, r, "ratio_parallel_composite_to_volpack_luminance",
           "parallel composite / VolPack luminance");
  ratioRow(out, r, "ratio_perspective_composite_to_volpack_rgb",
           "perspective composite / VolPack RGB");
  ratioRow(out, r, "ratio_parallel_composite_to_volpack_rgb", "parallel composite / VolPack RGB");
  ratioRow(out, r, "ratio_vtk_to_perspective_frame", "VTK / shear-warp perspective frame");
  ratioRow(out, r, "perspective_warp_share_of_frame", "perspective warp / frame (per frame)", 3);
  ratioRow(out, r, "parallel_warp_share_of_frame", "parallel warp / frame (per frame)", 3);
}

// --scaling-threads: the speed-up of N threads over --threads, frame by frame
// (thread_scaling.h).
void printScaling(const nlohmann::json& r, std::FILE* out) {
  if (!r.contains("scaling")) return;
  const nlohmann::json& t = r["scaling"];
  std::fprintf(out, "\nspeed-up of %d threads over %d (paired per frame; ratio of medians)%s\n",
               t["threads_used"].get<int>(), r["threads_used"].get<int>(),
               t["images_identical"].get<bool>() ? "" : "  IMAGES DIFFER");
  for (const char* projection : {"perspective", "parallel"}) {
    for (const char* stage : {"frame", "composite", "warp"}) {
      const std::string key = std::string("speedup_") + projection + "_" + stage;
      std::fprintf(out, "  %-24s %-10s %7s %7s\n", projection, stage, at(t, key.c_str(), 2).c_str(),
                   at(t, (key + "_of_medians").c_str(), 2).c_str());
    }
  }
}

void printCostModel(const nlohmann::json& r, std::FILE* out) {
  std::fprintf(out, "\ncost model (median per frame)      %14s %14s\n", "perspective", "parallel");
  costRow(out, r, "composite_ns_per_sample", "composite ns / sample", 2);
  costRow(out, r, "composite_ns_per_pixel_slice", "composite ns / pixel-slice visited", 2);
  costRow(out, r, "warp_ns_per_output_pixel", "warp ns / output pixel", 2);
  costRow(out, r, "samples_composited", "samples composited", 0);
  costRow(out, r, "pixel_slices_visited", "pixel-slices visited", 0);
  costRow(out, r, "runs_visited", "runs visited", 0);
  costRow(out, r, "slice_rows", "slice rows", 0);
  costRow(out, r, "classified_bytes_read", "classified bytes read", 0);
  costRow(out, r, "samples_skipped_opaque", "skipped opaque", 0);
  costRow(out, r, "samples_skipped_rle", "skipped by RLE", 0);
  costRow(out, r, "warped_pixels", "warped pixels", 0);
}

// One-off classification times and the PSNR of the reference frames.
void printSetupAndAccuracy(const nlohmann::json& r, std::FILE* out) {
  std::fprintf(out,
               "\nsetup ms: classify perspective axes %s, parallel axes %s, VolPack "
               "luminance %s, RGB %s\n",
               number(r["setup_ms"]["classify_perspective_axes"], 1).c_str(),
               number(r["setup_ms"]["classify_parallel_axes"], 1).c_str(),
               number(r["setup_ms"]["volpack_luminance_classify"], 1).c_str(),
               number(r["setup_ms"]["volpack_rgb_classify"], 1).c_str());
  if (r.contains("psnr_shearwarp_vs_reference")) {
    const auto& p = r["psnr_shearwarp_vs_reference"];
    std::fprintf(out,
                 "accuracy vs reference (%d frames, PSNR dB median/min): shear-warp "
                 "perspective %s/%s",
                 r["reference_frames"].get<int>(), number(p["median"], 1).c_str(),
                 number(p["min"], 1).c_str());
    for (const auto& [key, name] :
         {std::pair{"psnr_volpack_luminance_parallel_vs_reference", "VolPack luminance"},
          std::pair{"psnr_volpack_parallel_vs_reference", "VolPack RGB"}}) {
      const auto& v = r[key];
      if (v.is_object())
        std::fprintf(out, ", %s %s/%s", name, number(v["median"], 1).c_str(),
                     number(v["min"], 1).c_str());
    }
    std::fprintf(out, "\n");
  }
}

// VTK's peer, when it ran: its configuration and its frame 0 against the others.
void printVtk(const nlohmann::json& r, std::FILE* out) {
  const nlohmann::json& vtk = r["vtk"];
  const bool vtkRan = vtk["ran"].get<bool>();
  if (!vtkRan) return;
  std::fprintf(out,
               "vtk: VTK %s %s, %d of %d frames, warm-up %s ms, step %s voxel (%s world), "
               "opacity unit distance %s world; frame 0 PSNR %s dB vs reference, %s dB vs "
               "shear-warp\n",
               text(vtk, "vtk_version").c_str(), text(vtk, "mapper").c_str(),
               vtk["frames_rendered"].get<int>(), r["frames"].get<int>(),
               number(vtk["warmup_ms"], 1).c_str(),
               number(vtk["sample_distance_voxels"], 2).c_str(),
               number(vtk["sample_distance_world"], 5).c_str(),
               number(vtk["opacity_unit_distance_world"], 5).c_str(),
               number(vtk["psnr_frame0_vs_reference"], 1).c_str(),
               number(vtk["psnr_frame0_vs_shearwarp_perspective"], 1).c_str());
  if (vtk.contains("failure"))
    std::fprintf(out, "vtk peer stopped: %s\n", text(vtk, "failure").c_str());
}

}  // namespace

void printSummary(const nlohmann::json& r, std::FILE* out) {
  printSettings(r, out);
  printTimes(r, out);
  printRatios(r, out);
  printScaling(r, out);
  printCostModel(r, out);
  printSetupAndAccuracy(r, out);
  printVtk(r, out);
}

}  // namespace sw::bench
