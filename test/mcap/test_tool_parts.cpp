// The testable parts of humanav_record and humanav_play without DDS: topic selection, the
// channel plan of the player, its clock, and the command-line text helpers.
#include <humanav/mcap/cli/text.hpp>
#include <humanav/play/player.hpp>
#include <humanav/record/recorder.hpp>
#include <humanav/record/topic_selection.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace cli = humanav::mcap::cli;
namespace mcap = humanav::mcap;
namespace play = humanav::play;
namespace record = humanav::record;
namespace topics = humanav::topics;

namespace {
std::vector<std::string> names(const std::vector<const humanav::msg::TopicInfo*>& selected) {
  std::vector<std::string> out;
  for (auto* t : selected) out.emplace_back(t->name);
  return out;
}
}  // namespace

TEST(TopicSelection, DefaultsToEveryTopic) {
  EXPECT_EQ(record::select_topics(topics::all(), {}, {}).size(), topics::all().size());
}

TEST(TopicSelection, TakesNamesAndGlobsMinusExclusions) {
  auto selected = names(record::select_topics(topics::all(), {"camera/*", "imu"}, {"camera/bottom/image"}));
  EXPECT_EQ(selected, (std::vector<std::string>{"camera/top/image", "imu"}));
  auto no_sim = names(record::select_topics(topics::all(), {}, {"sim/*"}));
  EXPECT_TRUE(std::none_of(no_sim.begin(), no_sim.end(), [](auto& n) { return n.starts_with("sim/"); }));
  EXPECT_EQ(no_sim.size(), topics::all().size() - 4);
}

TEST(TopicSelection, RejectsTyposAndEmptySelections) {
  EXPECT_THROW(record::select_topics(topics::all(), {"camera/top/imag"}, {}), std::invalid_argument);
  EXPECT_THROW(record::select_topics(topics::all(), {}, {"nope/*"}), std::invalid_argument);
  EXPECT_THROW(record::select_topics(topics::all(), {"imu"}, {"imu"}), std::invalid_argument);
}

TEST(RecordingQos, KeepsEverythingOnReliableTopicsAndABufferOnSensors) {
  dds_history_kind_t kind;
  int32_t depth;
  auto sensor = record::recording_qos(humanav::msg::QosProfile::sensor);
  ASSERT_TRUE(dds_qget_history(sensor.get(), &kind, &depth));
  EXPECT_EQ(kind, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 64);
  for (auto profile : {humanav::msg::QosProfile::command, humanav::msg::QosProfile::latched}) {
    auto q = record::recording_qos(profile);
    ASSERT_TRUE(dds_qget_history(q.get(), &kind, &depth));
    EXPECT_EQ(kind, DDS_HISTORY_KEEP_ALL);
    dds_reliability_kind_t reliability;
    dds_duration_t blocking;
    ASSERT_TRUE(dds_qget_reliability(q.get(), &reliability, &blocking));
    EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  }
  dds_durability_kind_t durability;
  ASSERT_TRUE(dds_qget_durability(record::recording_qos(humanav::msg::QosProfile::latched).get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
}

TEST(RecorderProgress, ShowsTimeSizeAndTheBusiestTopics) {
  record::RecorderStatistics before, now;
  before.topics = {{"imu", 100, 0}, {"camera/top/image", 10, 0}, {"clock", 5, 0}};
  now.topics = {{"imu", 200, 0}, {"camera/top/image", 40, 0}, {"clock", 5, 0}};
  now.messages_written = 245;
  now.file_bytes = 3 * 1024 * 1024;
  auto line = record::progress_line(now, before, 1.0, 12.04);
  EXPECT_EQ(line, "recording 12.0 s: 245 msgs, 3.0 MiB | 100.0 Hz imu, 30.0 Hz camera/top/image");
  now.messages_dropped = 3;
  EXPECT_NE(record::progress_line(now, before, 1.0, 13).find("3 DROPPED"), std::string::npos);
}

namespace {
mcap::Summary summary_with(std::vector<std::tuple<uint16_t, std::string, std::string, std::string>> channels) {
  mcap::Summary s;
  uint16_t schema_id = 1;
  for (auto& [id, topic, schema_name, encoding] : channels) {
    s.schemas[schema_id] = mcap::Schema{schema_id, schema_name, "omgidl", {}};
    s.channels[id] = mcap::Channel{id, schema_id, topic, encoding, {}};
    ++schema_id;
  }
  return s;
}
const humanav::msg::TopicInfo* find(std::string_view name) { return topics::find(name); }
}  // namespace

TEST(PlayerPlan, PlaysKnownTopicsOfTheRecordedTypeAndSkipsTheRest) {
  auto summary = summary_with({{0, "camera/top/image", "humanav::msg::Image", "cdr"},
                               {1, "some/other/robot", "humanav::msg::Image", "cdr"},
                               {2, "imu", "humanav::msg::Image", "cdr"},
                               {3, "odometry", "humanav::msg::Odometry", "json"}});
  auto plan = play::plan_channels(summary, {}, find);
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_NE(plan[0].info, nullptr);
  EXPECT_EQ(plan[1].info, nullptr);
  EXPECT_EQ(plan[1].skip_reason, "not a topic of idl/topics.yaml");
  EXPECT_EQ(plan[2].info, nullptr);
  EXPECT_EQ(plan[2].skip_reason, "recorded as humanav::msg::Image, idl/topics.yaml has humanav::msg::Imu");
  EXPECT_EQ(plan[3].info, nullptr);
  EXPECT_EQ(plan[3].skip_reason, "message encoding 'json', not cdr");
}

TEST(PlayerPlan, FiltersByTopicAndRejectsFilterEntriesThatMatchNothing) {
  auto summary = summary_with({{0, "camera/top/image", "humanav::msg::Image", "cdr"},
                               {1, "camera/bottom/image", "humanav::msg::Image", "cdr"}});
  auto plan = play::plan_channels(summary, {"camera/b*"}, find);
  EXPECT_EQ(plan[0].info, nullptr);
  EXPECT_NE(plan[1].info, nullptr);
  EXPECT_THROW(play::plan_channels(summary, {"imu"}, find), std::invalid_argument);
}

TEST(PlaybackClock, SpacesMessagesByLogTimeOverRate) {
  using namespace std::chrono;
  auto t0 = play::PlaybackClock::Clock::now();
  play::PlaybackClock clock(2.0);
  clock.start(1'000'000'000, t0);
  EXPECT_EQ(clock.due(1'000'000'000), t0);
  EXPECT_EQ(duration_cast<milliseconds>(clock.due(2'000'000'000) - t0).count(), 500);
  EXPECT_EQ(clock.due(500), t0) << "earlier log times are due at once";
  EXPECT_THROW(play::PlaybackClock(0), std::invalid_argument);
  EXPECT_THROW(play::PlaybackClock(-1), std::invalid_argument);
}

TEST(PlayerProgress, ShowsPositionDurationAndCount) {
  play::PlayerStatistics s;
  s.position_s = 12.34;
  s.duration_s = 60;
  s.published = 370;
  EXPECT_EQ(play::progress_line(s, 1.0), "playing 12.3 / 60.0 s (x1): 370 msgs");
  s.loops_done = 1;
  s.rejected = 2;
  EXPECT_EQ(play::progress_line(s, 2.5), "playing 12.3 / 60.0 s (x2.5): 370 msgs, loop 2, 2 rejected");
}

TEST(CliText, SplitsListsAndFormatsUnits) {
  EXPECT_EQ(cli::split_list(" a, b,,c "), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(cli::split_lists({"a,b", "c"}), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(cli::split_list("").empty());
  EXPECT_EQ(cli::format_bytes(512), "512 B");
  EXPECT_EQ(cli::format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(cli::format_bytes(3ull << 30), "3.0 GiB");
  EXPECT_EQ(cli::format_seconds(12.34), "12.3 s");
  EXPECT_EQ(cli::format_seconds(3723), "1:02:03");
  EXPECT_TRUE(cli::matches_any("camera/top/image", {"camera/*"}));
  EXPECT_FALSE(cli::matches_any("imu", {"camera/*", "im"}));
}
