"""One persistent matplotlib figure shown through one ``ipywidgets.Image``.

Why this design: a widget's view must update in place, never stack a second plot, and behave
the same in JupyterLab 4, Notebook 7, a static HTML page and a headless test. The figure is
created once (``matplotlib.figure.Figure``, not pyplot, so nothing is auto-displayed), each
update changes its artists in place, and :meth:`FigureImage.render` re-encodes it as PNG into
the same ``Image`` widget. No ipympl, no ``clear_output`` flicker, nothing to go stale.
"""

from __future__ import annotations

import io

import ipywidgets as w
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image


class FigureImage:
    """A figure and the ``Image`` widget that shows it.

    Views lay the figure out once (:meth:`freeze_layout`) and then only change artists, so a
    render is one Agg draw plus a fast PNG encode (well under 100 ms for these sizes).
    """

    def __init__(self, figsize=(8, 3), dpi=80):
        self.figure = Figure(figsize=figsize, dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        self.image = w.Image(format="png")
        self.renders = 0

    def freeze_layout(self) -> None:
        self.figure.tight_layout()

    def render(self) -> None:
        self.canvas.draw()
        pixels = Image.frombuffer("RGBA", self.canvas.get_width_height(), self.canvas.buffer_rgba())
        buffer = io.BytesIO()
        pixels.save(buffer, format="png", compress_level=1)
        self.image.value = buffer.getvalue()
        self.renders += 1


class Shows:
    """Mixin: :meth:`show` displays the live widget with a static fallback.

    One display output carries both the widget view (rendered by JupyterLab or Notebook 7 when
    the kernel is live) and a PNG snapshot of the figure with a note (what a static HTML page or
    a viewer without a widget manager falls back to). So the course's site shows the picture,
    and the classroom gets the live widget, from the same cell.
    """

    def show(self):
        import base64

        from IPython.display import display

        png = base64.b64encode(self.view.image.value).decode("ascii")
        bundle = self.widget._repr_mimebundle_()
        bundle["image/png"] = png
        bundle["text/html"] = (f'<figure class="widget-snapshot"><img alt="{type(self).__name__}" src="data:image/png;base64,{png}"/>'
                               "<figcaption><em>A static snapshot of a live widget: run this notebook in Jupyter to move "
                               "its controls.</em></figcaption></figure>")
        bundle["text/plain"] = f"{type(self).__name__}: a live widget; open this notebook in Jupyter to use it."
        display(bundle, raw=True)
