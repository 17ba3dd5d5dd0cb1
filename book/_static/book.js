// Opened from disk (file://), a browser refuses the fetches that fill in search-result
// summaries; the results themselves work. Ask for summaries only where they can load.
if (typeof DOCUMENTATION_OPTIONS !== "undefined" && window.location.protocol === "file:") {
  DOCUMENTATION_OPTIONS.SHOW_SEARCH_SUMMARY = false;
}
