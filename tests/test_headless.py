"""Runs without a front end never write to the shell socket while a cell's reply is awaited.

nbclient echoes an Output widget's captured outputs to the kernel on the shell socket, and that
send can swallow the wake-up of the task waiting there for the cell's reply: the cell then waits
out its whole timeout (autograder/headless.py). The race itself is timing-dependent, so these
tests pin what removes it: no ``comm_msg`` goes out, and the captured output is still kept.
"""

import nbformat
import pytest
from nbclient import NotebookClient

from autograder.execute import CappedClient
from autograder.headless import HeadlessClient

CAPTURING_CELL = """\
import ipywidgets as widgets
from IPython.display import display
out = widgets.Output()
with out:
    print("inside the widget")
display(out)
"""


def run_recording_shell_sends(client_class):
    """Execute a notebook whose one cell prints into an Output widget; return it and the
    types of the messages the client sent on the shell socket."""
    sent = []

    class Recording(client_class):
        async def async_start_new_kernel_client(self):
            kc = await super().async_start_new_kernel_client()
            send = kc.shell_channel.send

            def record(msg):
                sent.append(msg["msg_type"])
                return send(msg)

            kc.shell_channel.send = record
            return kc

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(CAPTURING_CELL)])
    Recording(nb, timeout=60, kernel_name="python3").execute()
    return nb, sent


def captured_outputs(nb) -> list:
    states = nb.metadata["widgets"]["application/vnd.jupyter.widget-state+json"]["state"]
    return [o for s in states.values() if s["model_name"] == "OutputModel" for o in s["state"]["outputs"]]


@pytest.mark.parametrize("client_class", [HeadlessClient, CappedClient], ids=["tests-and-book", "grader"])
def test_no_comm_message_on_the_shell_socket_and_the_captured_output_is_kept(client_class):
    nb, sent = run_recording_shell_sends(client_class)
    assert "execute_request" in sent, "the recorder saw nothing: it is not wired to the shell socket"
    assert "comm_msg" not in sent, (
        "an Output widget's outputs were echoed to the kernel on the shell socket: that send can make "
        "the cell wait out its whole timeout (jupyter/nbclient#312)")
    texts = [o.get("text", "") for o in captured_outputs(nb)]
    assert texts == ["inside the widget\n"], f"the widget's captured output was lost or changed: {texts}"
    assert not any("inside the widget" in o.get("text", "") for o in nb.cells[0].outputs), (
        "the captured print leaked into the cell's own outputs: the Output widget stand-in is not in use")


def test_plain_nbclient_does_echo_so_the_test_above_can_fail():
    _, sent = run_recording_shell_sends(NotebookClient)
    assert "comm_msg" in sent, ("nbclient no longer echoes Output-widget state on the shell socket: "
                                "autograder/headless.py may be unnecessary now, check jupyter/nbclient#312")
