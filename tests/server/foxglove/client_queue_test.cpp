// ClientQueue: message data past the byte limit is dropped and counted, control ops always
// pass (up to four times the limit, then overflow), and the writer is started once.
#include <gtest/gtest.h>

#include "server/foxglove/client_queue.hpp"

namespace drift::foxglove {
namespace {

TEST(ClientQueue, MessageDataPastTheLimitIsDroppedAndCounted) {
  ClientQueue q(1000);
  EXPECT_TRUE(q.push_message(std::string(400, 'a')).start_writer);  // idle: start the writer
  EXPECT_FALSE(q.push_message(std::string(400, 'b')).start_writer);  // it is running
  const auto third = q.push_message(std::string(400, 'c'));          // 1200 > 1000
  EXPECT_TRUE(third.dropped);
  EXPECT_EQ(q.take_dropped(), 1u);
  EXPECT_EQ(q.take_dropped(), 0u);
  // Control ops pass even when message data no longer does.
  EXPECT_FALSE(q.push_control("{\"op\":\"unadvertise\"}"));
  EXPECT_EQ(q.pop()->data[0], 'a');
  EXPECT_EQ(q.pop()->data[0], 'b');
  EXPECT_EQ(q.pop()->data[0], '{');
  EXPECT_FALSE(q.pop());                                             // empty: the writer idles
  EXPECT_TRUE(q.push_message("x").start_writer);
  EXPECT_FALSE(q.overflowed());
}

TEST(ClientQueue, ControlOpsPastFourTimesTheLimitOverflowAndCloseTheQueue) {
  ClientQueue q(100);
  EXPECT_TRUE(q.push_control(std::string(300, 'a')));
  EXPECT_FALSE(q.push_control(std::string(90, 'b')));
  q.push_control(std::string(50, 'c'));  // 440 > 400
  EXPECT_TRUE(q.overflowed());
  EXPECT_FALSE(q.pop());
  EXPECT_FALSE(q.push_message("late").start_writer);
  q.close();
  EXPECT_FALSE(q.push_control("after close"));
}

}  // namespace
}  // namespace drift::foxglove
