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
    render is one Agg draw plus a fast PNG encode (well under 100 ms for these sizes). A view that
    names the artists its updates change draws only those (blitting) over a background drawn once.
    """

    def __init__(self, figsize=(8, 3), dpi=80):
        self.figure = Figure(figsize=figsize, dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        self.image = w.Image(format="png")
        self.renders = 0
        self._changing, self._background = [], None

    def freeze_layout(self, changing=()) -> None:
        """Lay the figure out once. ``changing``: the artists an update may change (lines, texts, an
        axis whose limits move). Everything else is drawn once, as a cached background, and each
        render restores it and draws only these, sorted by zorder (stable: pass them in the order the
        axes lists its children, so that ties fall as in a full draw): the same picture (tested) at a
        fraction of the text a full draw lays out."""
        self.figure.tight_layout()
        self._changing = sorted(changing, key=lambda artist: artist.get_zorder())
        for artist in self._changing:
            artist.set_animated(True)  # a full draw leaves animated artists out
        self._background = None

    def render(self) -> None:
        if self._changing:
            if self._background is None:
                self.canvas.draw()
                self._background = self.canvas.copy_from_bbox(self.figure.bbox)
            else:
                self.canvas.restore_region(self._background)
            for artist in self._changing:
                self.figure.draw_artist(artist)
        else:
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
