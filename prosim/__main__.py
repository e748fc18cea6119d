from prosim.cli import main

main()
