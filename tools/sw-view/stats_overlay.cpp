#include "sw-view/stats_overlay.h"

#include <imgui.h>

namespace sw::tools {

void StatsOverlay::rendered(double nowS, const FrameCost& cost) {
  mLast = cost;
  mRenderTimesS.push_back(nowS);
  while (!mRenderTimesS.empty() && nowS - mRenderTimesS.front() > 1.0) mRenderTimesS.pop_front();
}

void StatsOverlay::draw(double nowS, int eyeWidth, int eyeHeight, bool moving) const {
  int recent = 0;
  for (double t : mRenderTimesS) recent += nowS - t <= 1.0 ? 1 : 0;
  ImGui::SetNextWindowPos({ImGui::GetIO().DisplaySize.x - 10.0f, 10.0f}, ImGuiCond_Always,
                          {1.0f, 0.0f});
  ImGui::SetNextWindowBgAlpha(0.6f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs |
                                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoNav;
  ImGui::Begin("statistics", nullptr, flags);
  ImGui::Text("%d frames rendered in the last second", recent);
  ImGui::Text("%dx%d per eye, %d eye(s), quality %.3f%s", eyeWidth, eyeHeight, mLast.eyes,
              mLast.quality, moving ? " (coarse while moving)" : "");
  ImGui::Text("plan %.1f  setup %.1f  composite %.1f  warp %.1f ms", mLast.planMs, mLast.setupMs,
              mLast.compositeMs, mLast.warpMs);
  ImGui::Text("%.1f ms per frame, %.2f M samples", mLast.totalMs(),
              static_cast<double>(mLast.samples) / 1e6);
  if (mLast.ranks.empty()) {
    ImGui::Text("compositing on local threads");
  } else {
    drawRanks();
  }
  ImGui::End();
}

void StatsOverlay::drawRanks() const {
  ImGui::Text("compositing on %s", mLast.where.c_str());
  ImGui::Text("round trip %.1f  decode %.1f ms, reply %.1f KiB", mLast.roundTripMs, mLast.decodeMs,
              static_cast<double>(mLast.replyBytes) / 1024.0);
  for (const compositor::RankReport& r : mLast.ranks)
    ImGui::Text("rank %d: %lld rows, setup %.1f  composite %.1f  encode %.1f  %s %.1f ms", r.rank,
                static_cast<long long>(r.rows), r.setupMs, r.compositeMs, r.encodeMs,
                r.rank == 0 ? "gather" : "wait", r.rank == 0 ? r.gatherMs : r.waitMs);
}

}  // namespace sw::tools
