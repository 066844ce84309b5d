"""HTML pieces of the report and the sweep summary: a table, the page. Imports no other module of
this package."""
import html
import os


def table(rows, header):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>")
    return "\n".join(out) + "</table>"


CSS = """body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em;color:#222}
img{max-width:100%;display:block;margin:0.5em 0}table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#eee}
.missing{color:#a33;background:#fee;padding:0.4em}nav a{margin-right:1em}"""


def write_html(path, title, body, generator="chuteflow"):
    """Writes the page atomically; `generator` (the chuteflow that ran the script, its --version
    text) goes into <meta name='generator'>, by which `paired` knows whether a finished report
    is of this version."""
    text = (f"<!DOCTYPE html><html><head><meta charset='utf-8'>"
            f"<meta name='generator' content='{html.escape(generator, quote=True)}'><title>{html.escape(title)}</title>"
            f"<style>{CSS}</style></head><body>{body}</body></html>\n")
    write_atomic(path, text.encode("utf-8"))


def write_atomic(path, data):
    """Write bytes to path through a temporary file renamed into place; on failure the temporary
    file is removed and path is left as it was."""
    tmp = path + f".tmp{os.getpid()}"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp) and not os.path.isdir(tmp):
            os.remove(tmp)
        raise
