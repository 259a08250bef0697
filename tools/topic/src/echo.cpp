#include <humanav/cdr/decoder.hpp>
#include <humanav/cdr/printer.hpp>
#include <humanav/topic/commands.hpp>
#include <humanav/topic/subscription.hpp>

#include <iostream>

namespace humanav::topic {
namespace {

void print_sample(std::ostream& out, const cdr::StructType& type, const dds::RawSample& sample,
                  const EchoOptions& options) {
  cdr::PrintOptions print{options.max_items, !options.no_arrays};
  try {
    cdr::Value value = cdr::decode(type, sample.cdr);
    if (options.field.empty()) cdr::print_yaml(out, value, print);
    else cdr::print_yaml(out, value.select(options.field), print);
  } catch (const cdr::DecodeError& e) {
    std::cerr << "humanav_topic: a sample of " << sample.cdr.size() << " bytes: " << e.what() << "\n";
  } catch (const cdr::PathError& e) {  // e.g. an index beyond this sample's sequence
    std::cerr << "humanav_topic: --field " << options.field << ": " << e.what() << "\n";
  }
  out << "---\n" << std::flush;  // flushed per sample: echo is often piped into grep or head
}

}  // namespace

int run_echo(const EchoOptions& options, std::ostream& out) {
  const msg::TopicInfo& topic = lookup_topic(options.topic);
  cdr::Schema schema = cdr::Schema::parse(topic.type->schema);
  const cdr::StructType& type = schema.get_struct(topic.type_name);
  if (!options.field.empty()) {
    try {
      cdr::resolve_path(type, options.field);  // fail before waiting for data that cannot be printed
    } catch (const cdr::PathError& e) {
      throw UsageError("--field " + options.field + ": " + e.what());
    }
  }

  Subscription subscription(options.bus, topic);
  size_t printed = 0;
  subscription.run([&](const dds::RawSample& sample) {
    print_sample(out, type, sample, options);
    if (options.count > 0 && ++printed >= options.count) subscription.stop();
  });
  return 0;
}

}  // namespace humanav::topic
