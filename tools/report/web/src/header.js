/* FLIP report page (flip report). Plain ES2019 script, no modules: the report is opened from disk
 * (file://), where module scripts and fetch are blocked. Data comes from window.FLIP_REPORT (set by
 * the page's <page>.data.js); globals THREE (r111), THREE.OrbitControls and uPlot (1.6.32) come from
 * assets/. The file layout and data format are docs/report.md ("Files"): kinds run / sweep / index,
 * flipReport / flipReplay, data-figure ids. */
(function () {
  "use strict";

