// MathJax set-up.  The pages: pymdownx.arithmatex (generic mode) wraps $...$ and $$...$$ as \(...\) and
// \[...\] in elements of class "arithmatex".  The notebook pages (mkdocs-jupyter) keep the notebooks'
// $...$ and $$...$$ in their markdown cells (class "jp-RenderedMarkdown").  Only those elements are
// typeset.  The renderer itself is bundled in vendor/mathjax/ (SVG output: its glyphs are inside the
// one file, no font files), so the equations render without a network.
window.MathJax = {
  tex: {inlineMath: [["\\(", "\\)"], ["$", "$"]], displayMath: [["\\[", "\\]"], ["$$", "$$"]],
        processEscapes: true, processEnvironments: true},
  svg: {fontCache: "global"},
  options: {ignoreHtmlClass: ".*|", processHtmlClass: "arithmatex|jp-RenderedMarkdown"}
};
document$.subscribe(() => { MathJax.typesetPromise(); });
