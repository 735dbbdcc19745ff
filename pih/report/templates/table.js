// Sorting and filtering of the page's tables (no library): a click on a column's name sorts by it, numbers as
// numbers and gaps last; the selects and the text field of a .filters block hide the rows that do not match.
(function () {
  "use strict";

  function sortKey(row, index) {
    var cell = row.cells[index];
    if (!cell) { return ""; }
    return cell.hasAttribute("data-sort") ? cell.getAttribute("data-sort") : cell.textContent.trim();
  }

  function compareKeys(a, b) {
    if (a === b) { return 0; }
    if (a === "") { return 1; }
    if (b === "") { return -1; }
    var x = Number(a), y = Number(b);
    if (!isNaN(x) && !isNaN(y)) { return x - y; }
    return a.localeCompare(b, undefined, { numeric: true });
  }

  function sortBy(table, header) {
    var headers = Array.prototype.slice.call(table.tHead.rows[0].cells);
    var index = headers.indexOf(header);
    var ascending = header.getAttribute("aria-sort") !== "ascending";
    headers.forEach(function (h) { h.setAttribute("aria-sort", "none"); });
    header.setAttribute("aria-sort", ascending ? "ascending" : "descending");
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (r1, r2) {
      var order = compareKeys(sortKey(r1, index), sortKey(r2, index));
      if (sortKey(r1, index) === "" || sortKey(r2, index) === "") { return order; }
      return ascending ? order : -order;
    });
    rows.forEach(function (row) { body.appendChild(row); });
  }

  function applyFilters(block) {
    var table = document.getElementById(block.getAttribute("data-table"));
    if (!table) { return; }
    var wanted = {};
    block.querySelectorAll("[data-filter]").forEach(function (control) {
      wanted[control.getAttribute("data-filter")] = control.value;
    });
    var text = (wanted.text || "").trim().toLowerCase();
    var rows = table.tBodies[0].rows, shown = 0;
    for (var i = 0; i < rows.length; i++) {
      var row = rows[i];
      var visible = (!wanted.arm || row.getAttribute("data-arm") === wanted.arm) &&
        (!wanted.outcome || row.getAttribute("data-outcome") === wanted.outcome) &&
        (!text || row.textContent.toLowerCase().indexOf(text) !== -1);
      row.hidden = !visible;
      if (visible) { shown++; }
    }
    var count = block.querySelector(".count");
    if (count) { count.textContent = shown + " of " + rows.length + " rows"; }
  }

  document.querySelectorAll("table.sortable").forEach(function (table) {
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (header) {
      var button = header.querySelector("button.sort") || header;
      button.addEventListener("click", function () { sortBy(table, header); });
    });
  });
  document.querySelectorAll(".filters[data-table]").forEach(function (block) {
    block.querySelectorAll("[data-filter]").forEach(function (control) {
      control.addEventListener(control.tagName === "SELECT" ? "change" : "input", function () { applyFilters(block); });
    });
    applyFilters(block);
  });
})();
