"""A NotebookClient for runs without a front end: the grader's, the tests', the book's.

nbclient stands in for JupyterLab's Output widget: output a kernel routes into an
``ipywidgets.Output`` is kept in the widget's state, and nbclient echoes each change back to the
kernel as a ``comm_msg`` on the shell socket. It sends that echo from the task reading IOPub,
while another task of the same event loop waits on that shell socket for the cell's
``execute_reply``. A send can use up the socket's edge-triggered wake-up, so the waiting task
sleeps until its timeout although the reply is already there: the cell "takes" its whole
timeout and then carries on as if nothing happened (jupyter/nbclient#312, open).

Every chapter has an Output widget, so this is not rare: measured with nbclient 0.11.0 and
pyzmq 27.3.0 on a cell that prints and plots into an Output widget, 10 of 70 runs waited out a
6 s timeout; with the echo left out, none of 70 did. In the grader that costs a submission a
whole ``cell_timeout`` (60 s); in the test suite it failed chapter 08's time budget.

:class:`HeadlessClient` keeps everything else (the captured outputs land in the widget state
the notebook saves) and leaves the echo out. The price: code in the kernel that reads an Output
widget's ``outputs`` trait sees what the kernel set, not what the front end displayed; no
chapter does that, and without a front end nothing displayed it anyway.
"""
from __future__ import annotations

from nbclient import NotebookClient
from nbclient.output_widget import OutputWidget

OUTPUT_WIDGET = ("@jupyter-widgets/output", "OutputModel")


class UnechoedOutputWidget(OutputWidget):
    """nbclient's Output-widget stand-in, minus the echo of its outputs to the kernel."""

    def send(self, data=None, metadata=None, buffers=None) -> None:
        # the one message this stand-in sends; see the module docstring for why it is dropped
        return None


class HeadlessClient(NotebookClient):
    """NotebookClient that never writes to the shell socket while a cell's reply is awaited."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        module, model = OUTPUT_WIDGET
        self.widget_registry.setdefault(module, {})[model] = UnechoedOutputWidget
