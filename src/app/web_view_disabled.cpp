// SPDX-License-Identifier: Apache-2.0
// The build without cpp-httplib (PANONAV_WITH_WEB=OFF): a configuration that enables the live
// view is refused when the daemon starts, naming why.
#include "app/web_view.hpp"

namespace panonav::app {

struct WebView::State {};

Result<std::unique_ptr<WebView>> WebView::start(const WebConfig&, WebSources, WebLimits) {
  return unsupported(
      "web.enabled: this build has no live view (configure with -DPANONAV_WITH_WEB=ON and "
      "libcpp-httplib-dev installed)");
}

WebView::WebView(std::unique_ptr<State> state) : state_(std::move(state)) {}
WebView::~WebView() = default;
void WebView::stop() {}
int WebView::port() const {
  return 0;
}
std::string WebView::url() const {
  return {};
}

}  // namespace panonav::app
