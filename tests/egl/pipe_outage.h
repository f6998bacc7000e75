#pragma once
// What the tests that kill one pipe's compositor group mid-run check in sw-display's --stats
// file (display_failure_test.cpp, display_hand_rejoin_test.cpp): every frame of the other pipe
// is fresh, and the killed pipe goes from fresh to not fresh and back to fresh for good.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace sw::test::display {

// The status of pipe `pipe` in each frame of `perFrame`, one letter a frame ('f' fresh, 's'
// stale, 'l' lost), expecting (non-fatally) every frame of pipe `healthy` fresh.
inline std::string pipeStatusLetters(const nlohmann::json& perFrame, size_t pipe, size_t healthy) {
  std::string letters;
  for (size_t f = 0; f < perFrame.size(); ++f) {
    const nlohmann::json& pipes = perFrame[f].at("pipes");
    EXPECT_EQ(pipes.at(healthy).at("status"), "fresh") << "frame " << f;
    letters += pipes.at(pipe).at("status").get<std::string>()[0];
  }
  return letters;
}

struct PipeOutage {
  size_t down = 0;  // the first frame not fresh
  size_t back = 0;  // the first fresh frame after it
};

// The one outage in `letters`, which must begin at frame `notBefore` or later (the kill) and
// end, with every later frame fresh; nothing (and a test failure naming why) otherwise.
inline std::optional<PipeOutage> theOneOutage(const std::string& letters, size_t notBefore) {
  PipeOutage outage;
  outage.down = letters.find_first_not_of('f');
  if (outage.down == std::string::npos) {
    ADD_FAILURE() << "the killed pipe was never stale or lost";
    return std::nullopt;
  }
  EXPECT_GE(outage.down, notBefore) << letters;
  outage.back = letters.find('f', outage.down);
  if (outage.back == std::string::npos) {
    ADD_FAILURE() << "the pipe never came back: " << letters;
    return std::nullopt;
  }
  EXPECT_EQ(letters.find_first_not_of('f', outage.back), std::string::npos)
      << "the pipe failed again after it came back: " << letters;
  return outage;
}

}  // namespace sw::test::display
