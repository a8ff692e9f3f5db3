"""The technical document as PDF: Markdown → HTML (python-markdown) → pages (PyMuPDF's Story), the
figures read from beside the document. The one module that imports markdown and pymupdf."""

from __future__ import annotations

from pathlib import Path

CSS = ("body{font-family:sans-serif;font-size:9pt} h1{font-size:16pt} h2{font-size:13pt} h3{font-size:10pt}"
       " table{border-collapse:collapse} td,th{border:1px solid #999;padding:2px 4px;font-size:7pt} img{width:420px}")


def check_available() -> None:
    import markdown  # noqa: F401
    import pymupdf  # noqa: F401


def markdown_to_pdf(md_path: Path, pdf_path: Path) -> int:
    """Write pdf_path from md_path (A4, images resolved beside it); return the page count."""
    import markdown
    import pymupdf

    html = markdown.markdown(md_path.read_text(), extensions=["tables"])
    story = pymupdf.Story(html=html, user_css=CSS, archive=pymupdf.Archive(str(md_path.parent)))
    page = pymupdf.paper_rect("a4")
    writer = pymupdf.DocumentWriter(str(pdf_path))
    pages, more = 0, True
    while more:
        device = writer.begin_page(page)
        more, _ = story.place(page + (40, 40, -40, -40))
        story.draw(device)
        writer.end_page()
        pages += 1
    writer.close()
    return pages


def pdf_summary(pdf_path: Path) -> dict:
    """Pages, embedded images and the text of a PDF (what a test checks)."""
    import pymupdf

    with pymupdf.open(str(pdf_path)) as doc:
        return {"pages": doc.page_count, "images": sum(len(p.get_images()) for p in doc),
                "text": "".join(p.get_text() for p in doc)}
