# The Jupyter Book configuration of the course's site; scripts/website.py copies it into build/site-src/.
title: Teaching a Robot Arm to Crawl
author: the crawlerlib course
logo: ""
only_build_toc_files: true
execute:
  execute_notebooks: "off"
html:
  favicon: favicon.png
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_multitoc_numbering: false
  extra_footer: "Every number on these pages was computed by the notebook it appears in."
launch_buttons:
  notebook_interface: ""
  binderhub_url: ""
  colab_url: ""
  thebe: false
sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  local_extensions:
    crawlerlib_site: _ext
  config:
    intersphinx_mapping: {}
    nb_ipywidgets_js: {}
    nb_mime_priority_overrides:
      - ["html", "application/vnd.jupyter.widget-view+json", null]
      - ["html", "application/vnd.jupyter.widget-state+json", null]
    nb_render_markdown_format: myst
    html_show_copyright: false
    html_context:
      default_mode: light
    html_theme_options:
      navigation_with_keys: true
      use_download_button: false
      use_fullscreen_button: false
