// Publishes one Image and reads it back through the installed humanav libraries.
#include <humanav/dds/reader.hpp>
#include <humanav/dds/writer.hpp>
#include <humanav/topics.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  if (argc < 3) return 2;
  humanav::dds::Participant participant(static_cast<dds_domainid_t>(std::stoi(argv[1])), argv[2]);
  humanav::dds::Writer<humanav_msg_Image> writer(participant, humanav::topics::demo_test_pattern_reliable);
  humanav::dds::Reader<humanav_msg_Image> reader(participant, humanav::topics::demo_test_pattern_reliable);
  if (!writer.wait_for_readers(1, 5s)) return 1;
  humanav::msg::Owned<humanav_msg_Image> image;
  humanav::msg::assign(image->encoding, "mono8");
  image->width = image->height = image->step = 4;
  humanav::msg::resize(image->data, 16)[5] = 42;
  writer.write(*image);
  for (int i = 0; i < 500; ++i) {
    for (auto& r : reader.take())
      if (r.data->data._length == 16 && r.data->data._buffer[5] == 42) {
        std::printf("downstream: received the image through find_package(humanav)\n");
        return 0;
      }
    std::this_thread::sleep_for(10ms);
  }
  return 1;
}
