// MathJax set-up.  The renderer itself is bundled in vendor/mathjax/ (SVG output: its glyphs are inside
// the one file, no font files), so the equations render without a network.
// - The pages: pymdownx.arithmatex (generic mode) wraps $...$ and $$...$$ as \(...\) and \[...\] in
//   elements of class "arithmatex"; only those are typeset.
// - The notebook pages (mkdocs-jupyter; this script runs after their body, so it can tell them apart)
//   keep the notebooks' own $...$ and $$...$$ in their markdown cells, down in paragraphs and table
//   cells: there everything but code and outputs is typeset, with $ delimiters.
const notebookPage = document.querySelector(".jp-Notebook") !== null;
window.MathJax = {
  tex: {
    inlineMath: notebookPage ? [["$", "$"], ["\\(", "\\)"]] : [["\\(", "\\)"]],
    displayMath: notebookPage ? [["$$", "$$"], ["\\[", "\\]"]] : [["\\[", "\\]"]],
    processEscapes: true, processEnvironments: true
  },
  svg: {fontCache: "global"},
  options: notebookPage
    ? {ignoreHtmlClass: "tex2jax_ignore|jp-OutputArea|md-header|md-sidebar|md-footer", processHtmlClass: "jp-RenderedMarkdown"}
    : {ignoreHtmlClass: ".*|", processHtmlClass: "arithmatex"}
};
if (typeof document$ !== "undefined") {  // Material's page observable: typeset again after instant navigation
  document$.subscribe(() => { MathJax.typesetPromise(); });
}
