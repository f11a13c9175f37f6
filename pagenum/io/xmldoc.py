"""Reading XML a user gives us, with the line of every element, checked against a shipped schema.

The G+Smo files (the authors' catalogs, boundary curves, multipatches) are
read through :func:`parse_xml`: a small element tree (:class:`Node`) built
with :mod:`xml.sax`, whose locator gives every element its line, so that a
message can say "line 17, <KnotVector>".  :func:`as_document` turns a tree
into plain JSON data (attributes as ``"@name"``, text as ``"#text"``,
children grouped by tag in lists) so that the same JSON Schema machinery as
for the JSON inputs (:mod:`pagenum.io.jsonio`) checks the structure;
:func:`check_document` reports the first violation with its element and line.

Hostile XML is refused by the reader itself, whatever the libexpat version
allows: any ``<!DOCTYPE`` (no format here has a DTD, and entity expansion and
external entities need one) and elements nested deeper than
:data:`~pagenum.io.limits.MAX_XML_DEPTH`, each with one line naming the file
and the line.  :func:`screen_xml` applies the same rules to a file that
another library then reads (SVG, GraphML).
"""
from __future__ import annotations

import xml.sax
from dataclasses import dataclass, field

from ..errors import PagError
from .jsonio import problems
from .limits import MAX_XML_DEPTH

TRUNCATION = ("no element found", "unclosed token", "unclosed CDATA section", "partial character")
"""libexpat's messages for a document that stops early (only these say "truncated?")."""


class _Refused(Exception):
    """Raised from a handler: the XML is well-formed so far but refused (``why``, at ``line``)."""

    def __init__(self, line, why):
        super().__init__(why)
        self.line, self.why = line, why


@dataclass
class Node:
    """One element: tag, attributes, text (the character data directly inside
    it, joined), children and the line of its start tag."""

    tag: str
    attrib: dict
    line: int
    text: str = ""
    children: list = field(default_factory=list)
    text_line: int = 0  # the line where the element's text starts

    def find(self, tag):
        """The first child with ``tag``, or None."""
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag):
        return [c for c in self.children if c.tag == tag]

    def iter(self, tag):
        """This element and all below it with ``tag``, in document order."""
        if self.tag == tag:
            yield self
        for c in self.children:
            yield from c.iter(tag)

    def get(self, name, default=None):
        return self.attrib.get(name, default)

    def where(self):
        return f"line {self.line}, <{self.tag}>"


class _Screen(xml.sax.ContentHandler):
    """Refuses a DTD (as the parser's lexical handler) and deep nesting; builds
    nothing.  ``check(tag, attributes)`` may return a reason to refuse an element."""

    def __init__(self, check=None):
        super().__init__()
        self.locator, self.depth, self.check = None, 0, check

    def line(self):
        return self.locator.getLineNumber() if self.locator else 0

    def setDocumentLocator(self, locator):
        self.locator = locator

    def startDTD(self, name, public_id, system_id):
        raise _Refused(self.line(), f"a <!DOCTYPE {name}> declaration, refused: these files need no DTD (entity "
                                    "expansion and external entities come with one); delete it")

    def endDTD(self):
        pass

    def startCDATA(self):
        pass

    def endCDATA(self):
        pass

    def comment(self, content):
        pass

    def startElement(self, name, attrs):
        self.depth += 1
        if self.depth > MAX_XML_DEPTH:
            raise _Refused(self.line(), f"<{name}> is nested {self.depth} elements deep; at most {MAX_XML_DEPTH} "
                                        "levels are accepted")
        why = self.check(name, attrs) if self.check else None
        if why:
            raise _Refused(self.line(), f"<{name}> {why}")

    def endElement(self, name):
        self.depth -= 1


class _Builder(_Screen):
    def __init__(self):
        super().__init__()
        self.stack, self.root = [], None
        self.texts = []

    def startElement(self, name, attrs):
        super().startElement(name, attrs)
        node = Node(name, dict(attrs.items()), self.locator.getLineNumber())
        if self.stack:
            self.stack[-1].children.append(node)
        else:
            self.root = node
        self.stack.append(node)
        self.texts.append([])

    def characters(self, content):
        if self.stack:
            if not self.texts[-1]:
                self.stack[-1].text_line = self.locator.getLineNumber()
            self.texts[-1].append(content)

    def endElement(self, name):
        super().endElement(name)
        node = self.stack.pop()
        node.text = "".join(self.texts.pop())


def _run(path, handler, error):
    """Parse ``path`` with ``handler`` (a :class:`_Screen`) under the rules of the module docstring."""
    parser = xml.sax.make_parser()
    for feature in (xml.sax.handler.feature_external_ges, xml.sax.handler.feature_external_pes):
        parser.setFeature(feature, False)  # never fetch external entities
    parser.setContentHandler(handler)
    parser.setProperty(xml.sax.handler.property_lexical_handler, handler)  # startDTD refuses a DOCTYPE
    try:
        with open(path, "rb") as fh:
            parser.parse(fh)
    except OSError as exc:
        raise error(f"{path}: cannot read: {exc.strerror or exc}") from None
    except _Refused as exc:
        raise error(f"{path}: line {exc.line}: {exc.why}") from None
    except xml.sax.SAXParseException as exc:
        msg = exc.getMessage()
        hint = "; truncated?" if msg.startswith(TRUNCATION) else ""
        if msg == "undefined entity":
            hint = "; these files use no entities beyond &lt; &gt; &amp; &quot; &apos;"
        raise error(f"{path}: line {exc.getLineNumber()}, column {exc.getColumnNumber()}: not well-formed XML "
                    f"({msg}){hint}") from None


def screen_xml(path, error=PagError, check=None):
    """Check that ``path`` is well-formed XML without a DTD and not nested too
    deeply (the module docstring), before another library reads it;
    ``check(tag, attributes)`` returns what is wrong with an element, or None."""
    _run(path, _Screen(check), error)


def parse_xml(path, error=PagError) -> Node:
    """The element tree of the XML file ``path``; a file that cannot be read,
    is not well-formed XML or is refused (a DTD, deep nesting) raises
    ``error`` naming the file and the line."""
    builder = _Builder()
    _run(path, builder, error)
    if builder.root is None:
        raise error(f"{path}: no XML element found")
    return builder.root


def as_document(node: Node) -> dict:
    """``{root tag: data}``: the tree as JSON data for a schema, see the module docstring."""
    return {node.tag: _data(node)}


def _data(node):
    out = {f"@{k}": v for k, v in node.attrib.items()}
    if node.text.strip():
        out["#text"] = node.text
    for c in node.children:
        out.setdefault(c.tag, []).append(_data(c))
    return out


def _node_at(root, parts):
    """The deepest element on the JSON path ``parts`` of :func:`as_document`, and the rest of the path."""
    node, rest = root, list(parts[1:])  # parts[0] is the root tag
    while len(rest) >= 2 and isinstance(rest[1], int) and not str(rest[0]).startswith(("@", "#")):
        kids = node.findall(rest[0])
        if rest[1] >= len(kids):
            break
        node, rest = kids[rest[1]], rest[2:]
    return node, rest


def check_document(root: Node, schema_ref, where, error=PagError):
    """Raise ``error`` with the first violation of the schema, naming the
    element, its line and the attribute or text at fault."""
    n, parts, message = problems(as_document(root), schema_ref)
    if n:
        node, rest = _node_at(root, parts)
        what = ""
        if rest and str(rest[0]).startswith("@"):
            what = f" attribute {rest[0][1:]}"
        elif rest and rest[0] == "#text":
            what = " text"
        elif rest:
            what = f" <{rest[0]}>"
        raise error(f"{where}: {node.where()}{what}: {message}")
    return root
