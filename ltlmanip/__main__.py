from ltlmanip.cli.main import main

main()
