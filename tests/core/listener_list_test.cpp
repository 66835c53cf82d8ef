// ListenerList (core/listener_list.h): changed while it notifies, and copied (issue 13, defect 4:
// the annotation's listener map was iterated while a listener unsubscribed, and copies carried
// the original's listeners).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/listener_list.h"

namespace pcan::core {
namespace {

// "a1": who heard which notice.
std::string tag(char who, int n) {
  std::string s(1, who);
  s += std::to_string(n);
  return s;
}

TEST(ListenerList, AListenerMayUnsubscribeItselfOrAnotherWhileCalled) {
  ListenerList<int> list;
  std::vector<std::string> heard;
  std::size_t a = 0, b = 0, c = 0;
  a = list.subscribe([&](int n) {
    heard.push_back(tag('a', n));
    list.unsubscribe(a);  // itself: this call goes on safely
    list.unsubscribe(b);  // another, not yet called: it is not called
  });
  b = list.subscribe([&](int n) { heard.push_back(tag('b', n)); });
  c = list.subscribe([&](int n) {
    heard.push_back(tag('c', n));
    if (n == 1) list.subscribe([&](int m) { heard.push_back(tag('d', m)); });  // heard from the next
  });
  list.notify(1);
  EXPECT_EQ(heard, (std::vector<std::string>{"a1", "c1"}));
  list.notify(2);
  EXPECT_EQ(heard, (std::vector<std::string>{"a1", "c1", "c2", "d2"}));
  list.unsubscribe(c);
  list.unsubscribe(12345);  // unknown: nothing
  list.notify(3);
  EXPECT_EQ(heard.back(), "d3");
  EXPECT_EQ(list.size(), 1u);
}

TEST(ListenerList, ACopyHasNoListenersAndAMoveTakesThem) {
  ListenerList<int> list;
  int calls = 0;
  list.subscribe([&](int) { ++calls; });
  const ListenerList<int> copy = list;
  copy.notify(1);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(copy.size(), 0u);
  ListenerList<int> moved = std::move(list);
  moved.notify(1);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace pcan::core
