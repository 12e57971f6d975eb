// SPDX-License-Identifier: Apache-2.0
// The live view's page (/): the newest overlay, fetched again as each one loads, and the
// sector table, refreshed from /sectors.json. Self-contained HTML, no external scripts or fonts.
#pragma once

namespace panonav::app {

const char* web_page_html();

}  // namespace panonav::app
